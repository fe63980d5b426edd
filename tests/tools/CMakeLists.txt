# SPDX-License-Identifier: MIT
# CLI cases: each runs the real `motif` binary and checks exit code and output.
set(D ${PROJECT_SOURCE_DIR}/tests/data)
set(B ${D}/bad)

function(motif_cli_test name code)
  cmake_parse_arguments(A "" "STDERR;STDOUT" "ARGS" ${ARGN})
  string(REPLACE ";" "|" args "${A_ARGS}")
  set(defs "-DCMD=$<TARGET_FILE:motif>|${args}" -DEXPECT_CODE=${code})
  if(A_STDERR)
    list(APPEND defs "-DEXPECT_STDERR=${A_STDERR}")
  endif()
  if(A_STDOUT)
    list(APPEND defs "-DEXPECT_STDOUT=${A_STDOUT}")
  endif()
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
endfunction()

# motif info on the bundled samples.
motif_cli_test(info_bvh 0 ARGS info ${D}/131_01.bvh STDOUT "frames +994.*fps +120.*rig +cmu-bvh")
motif_cli_test(info_amc 0 ARGS info ${D}/charleston1.amc ${D}/charleston2.amc
               STDOUT "frames +506.*frames +546")
motif_cli_test(info_json 0 ARGS info --json ${D}/131_02.bvh
               STDOUT "\"path\":.*\"format\":\"bvh\".*\"joints\":31.*\"frames\":1247.*\"fps\":120")
motif_cli_test(info_fps_override 0 ARGS info --fps 60 ${D}/charleston1.amc STDOUT "fps +60")
motif_cli_test(info_explicit_asf 0 ARGS info --asf ${D}/charleston.asf ${B}/noasf/orphan.amc
               STDOUT "frames +3")

# Every malformed-input rule: "error: <file>:<line>: <what was expected>", exit code 2.
motif_cli_test(bad_empty 2 ARGS info ${B}/empty.bvh STDERR "^error: [^\n]*empty.bvh:1: .*expected")
motif_cli_test(bad_truncated 2 ARGS info ${B}/truncated.bvh STDERR "^error: [^\n]*truncated.bvh:[0-9]+: .*expected")
motif_cli_test(bad_not_a_number 2 ARGS info ${B}/not_a_number.bvh STDERR "^error: [^\n]*not_a_number.bvh:20: expected a number.*'abc'")
motif_cli_test(bad_wrong_count 2 ARGS info ${B}/wrong_count.bvh STDERR "^error: [^\n]*wrong_count.bvh:[0-9]+: .*expected 9")
motif_cli_test(bad_nan 2 ARGS info ${B}/nan.bvh STDERR "^error: [^\n]*nan.bvh:20: .*nan")
motif_cli_test(bad_infinity 2 ARGS info ${B}/infinity.bvh STDERR "^error: [^\n]*infinity.bvh:20: .*inf")
motif_cli_test(bad_frames_missing 2 ARGS info ${B}/frames_mismatch.bvh STDERR "^error: [^\n]*frames_mismatch.bvh:[0-9]+: .*frame 2 of 2")
motif_cli_test(bad_frames_extra 2 ARGS info ${B}/frames_extra.bvh STDERR "^error: [^\n]*frames_extra.bvh:[0-9]+: .*Frames")
motif_cli_test(bad_unknown_bone 2 ARGS info ${B}/unknown_bone.amc STDERR "^error: [^\n]*unknown_bone.amc:9: unknown bone 'lelbow'")
motif_cli_test(bad_amc_wrong_count 2 ARGS info ${B}/amc_wrong_count.amc STDERR "^error: [^\n]*amc_wrong_count.amc:39: expected 3 values")
motif_cli_test(bad_amc_truncated 2 ARGS info ${B}/amc_truncated.amc STDERR "^error: [^\n]*amc_truncated.amc:[0-9]+: .*frame 2")
motif_cli_test(bad_missing_asf 2 ARGS info ${B}/noasf/orphan.amc STDERR "^error: [^\n]*orphan.amc: no .asf.*--asf")
motif_cli_test(bad_missing_file 2 ARGS info ${B}/does_not_exist.bvh STDERR "^error: [^\n]*does_not_exist.bvh: file not found")
motif_cli_test(bad_extension 2 ARGS info ${D}/charleston.asf STDERR "^error: [^\n]*charleston.asf: unknown file type")

# Bad arguments.
motif_cli_test(bad_no_subcommand 2 STDERR "^error: ")
motif_cli_test(bad_unknown_subcommand 2 ARGS frobnicate STDERR "^error: ")
motif_cli_test(bad_no_files 2 ARGS info STDERR "^error: .*files")
motif_cli_test(bad_fps_negative 2 ARGS info --fps -3 ${D}/131_01.bvh STDERR "^error: .*fps")
motif_cli_test(bad_fps_text 2 ARGS info --fps fast ${D}/131_01.bvh STDERR "^error: .*fps")
motif_cli_test(help 0 ARGS --help STDOUT "info")

# motif mine.
motif_cli_test(mine_summary 0 ARGS mine ${D}/charleston1.amc ${D}/charleston2.amc
               STDOUT "motif mine: 2 inputs, 1052 frames.*0-based.*group [0-9]+ \\(rank 1, body\\): [0-9]+ occurrences of .* s, score [0-9.]+, significance.*charleston[12].amc .*score [0-9.]+  \\(exemplar\\)")
motif_cli_test(mine_json 0 ARGS mine ${D}/131_01.bvh ${D}/131_02.bvh --json -
               STDOUT "\"format\": \"motifstream.mine/2\".*\"inputs\".*\"first_frame\": 994.*\"groups\".*\"rank\": 1.*\"part\": \"body\".*\"significance\".*\"exemplar\".*\"id\".*\"global_start\".*\"start_s\".*\"score\".*\"distance\".*\"stats\".*\"frames_per_second\"")
motif_cli_test(mine_events 0 ARGS mine ${D}/131_02.bvh --events -
               STDOUT "\"type\":\"onset\".*\"type\":\"instance\".*\"type\":\"groups\"")
motif_cli_test(mine_paper_mode 0 ARGS mine ${D}/131_02.bvh --paper --epsilon paper --k 16 --branching 2
               STDOUT "motif mine: 1 input")
motif_cli_test(mine_bad_lambda 2 ARGS mine ${D}/131_02.bvh --lambda -1 STDERR "^error: .*lambda")
motif_cli_test(mine_bad_epsilon 2 ARGS mine ${D}/131_02.bvh --epsilon big STDERR "^error: --epsilon: expected 'auto', 'paper' or a positive number")
motif_cli_test(mine_bad_groups 2 ARGS mine ${D}/131_02.bvh --groups 0 STDERR "^error: --groups")
motif_cli_test(mine_bad_index 2 ARGS mine ${D}/131_02.bvh --index annoy STDERR "^error: .*index")
motif_cli_test(mine_bad_k 2 ARGS mine ${D}/131_02.bvh --k 0 STDERR "^error: .*k")
motif_cli_test(mine_bad_weights 2 ARGS mine ${D}/131_02.bvh --weights "Hips" STDERR "^error: --weights: .*PATTERN=WEIGHT")
motif_cli_test(mine_no_weighted_joint 2 ARGS mine ${D}/131_02.bvh --weights "*=0" STDERR "^error: no joint has a positive weight")
motif_cli_test(mine_bad_json_folder 2 ARGS mine ${D}/131_02.bvh --json /nonexistent/dir/out.json STDERR "^error: --json: folder")
motif_cli_test(mine_mixed_rigs 2 ARGS mine ${D}/131_02.bvh ${D}/charleston1.amc STDERR "^error: input 2 has another skeleton")
motif_cli_test(mine_bad_file 2 ARGS mine ${B}/nan.bvh STDERR "^error: [^\n]*nan.bvh:20: ")
motif_cli_test(mine_bad_window 2 ARGS mine ${D}/131_02.bvh --window 0.5 STDERR "^error: window must be at least")

# motif report / export: bad input and unwritable outputs.
motif_cli_test(report_bad_file 2 ARGS report ${B}/nan.bvh -o r.html STDERR "^error: [^\n]*nan.bvh:20: ")
motif_cli_test(report_no_output 2 ARGS report ${D}/131_02.bvh STDERR "^error: .*output")
motif_cli_test(report_bad_folder 2 ARGS report ${D}/131_02.bvh -o /nonexistent/dir/r.html
               STDERR "^error: -o: folder '/nonexistent/dir' does not exist")
motif_cli_test(report_bad_lambda 2 ARGS report ${D}/131_02.bvh -o r.html --lambda -1 STDERR "^error: .*lambda")
motif_cli_test(mine_html_bad_folder 2 ARGS mine ${D}/131_02.bvh --html /nonexistent/dir/r.html
               STDERR "^error: --html: folder '/nonexistent/dir' does not exist")
motif_cli_test(export_bad_file 2 ARGS export ${B}/nan.bvh -o clips STDERR "^error: [^\n]*nan.bvh:20: ")
motif_cli_test(export_no_output 2 ARGS export ${D}/131_02.bvh STDERR "^error: .*output")
motif_cli_test(export_mixed_rigs 2 ARGS export ${D}/131_02.bvh ${D}/charleston1.amc -o clips
               STDERR "^error: input 2 has another skeleton")
# A target that cannot be written (here: a folder) is an error, and no temporary file remains.
add_test(NAME cli.report_unwritable COMMAND ${CMAKE_COMMAND} -DMOTIF=$<TARGET_FILE:motif> -DDATA=${D}
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report_unwritable -P ${CMAKE_CURRENT_SOURCE_DIR}/report_unwritable.cmake)
set_tests_properties(cli.report_unwritable PROPERTIES LABELS cli)

# The report in a real browser (headless Chromium; skipped with a message where it is absent).
add_test(NAME cli.report_browser COMMAND ${CMAKE_COMMAND} -DMOTIF=$<TARGET_FILE:motif> -DDATA=${D}
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report_browser -P ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.cmake)
set_tests_properties(cli.report_browser PROPERTIES LABELS "cli;browser" TIMEOUT 600
                     SKIP_REGULAR_EXPRESSION "SKIPPED: chromium not found")

# motif export round trip (reads the clips back with the stream readers).
add_executable(motif_export_tests export_test.cc)
target_link_libraries(motif_export_tests PRIVATE motif::stream motif_test_support GTest::gtest_main
                      nlohmann_json::nlohmann_json motif_warnings motif_sanitize)
target_compile_definitions(motif_export_tests PRIVATE MOTIF_BIN="$<TARGET_FILE:motif>")
add_dependencies(motif_export_tests motif)
gtest_discover_tests(motif_export_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli TIMEOUT 300)

# Reading the mine document (a tools source compiled into its test).
add_executable(motif_mined_doc_tests mined_doc_test.cc ${PROJECT_SOURCE_DIR}/tools/motif/mined_doc.cc)
target_include_directories(motif_mined_doc_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/motif)
target_link_libraries(motif_mined_doc_tests PRIVATE motif::core GTest::gtest_main nlohmann_json::nlohmann_json
                      motif_warnings motif_sanitize)
gtest_discover_tests(motif_mined_doc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# motif mine on the hnswlib backend.
if(MOTIF_WITH_HNSWLIB)
  motif_cli_test(mine_hnsw 0 ARGS mine --index hnsw ${D}/131_01.bvh ${D}/131_02.bvh
                 STDOUT "motif mine: 2 inputs.*group [0-9]+ \\(rank 1, body\\): [0-9]+ occurrences")
  set(bench_indexes "exact;hnsw")
else()
  set(bench_indexes "exact")
endif()

# motif bench on the bundled charleston clips (no shared data needed): the JSON document.
string(REPLACE ";" "," bench_list "${bench_indexes}")
add_test(NAME cli.bench_json COMMAND ${CMAKE_COMMAND}
         "-DCMD=$<TARGET_FILE:motif>|bench|${D}/charleston1.amc|${D}/charleston2.amc|--frames|2e4|--repeats|1|--recall-queries|20|--index|${bench_list}|--json|-"
         -DFRAMES=20000 "-DEXPECT_INDEXES=${bench_indexes}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_json.cmake)
set_tests_properties(cli.bench_json PROPERTIES LABELS cli)
motif_cli_test(bench_table 0 ARGS bench ${D}/charleston1.amc ${D}/charleston2.amc --frames 5000 --repeats 2 --index exact
               STDOUT "motif bench: 5000 frames.*index +frames/s.*\nexact +[0-9]+.*medians of 2 runs")
motif_cli_test(bench_memory_curve 0 ARGS bench ${D}/charleston1.amc ${D}/charleston2.amc --frames 5000 --repeats 1
               --index exact --window 12 --memory-curve --recall-queries 0 STDOUT "rss at +1000 frames.*rss at +5000 frames")
motif_cli_test(bench_bad_frames 2 ARGS bench ${D}/charleston1.amc --frames lots STDERR "^error: --frames: expected a whole number")
motif_cli_test(bench_bad_frames_fraction 2 ARGS bench ${D}/charleston1.amc --frames 2.5e3.1 STDERR "^error: --frames")
motif_cli_test(bench_bad_frames_small 2 ARGS bench ${D}/charleston1.amc --frames 10 STDERR "^error: --frames")
motif_cli_test(bench_bad_index 2 ARGS bench ${D}/charleston1.amc --frames 5000 --index exact,annoy STDERR "^error: --index: unknown index 'annoy'")
motif_cli_test(bench_bad_repeats 2 ARGS bench ${D}/charleston1.amc --repeats 0 STDERR "^error: .*repeats")
motif_cli_test(bench_bad_sources 2 ARGS bench ${D}/charleston1.amc --sources 3 STDERR "^error: --sources 3 but only 1 files")
motif_cli_test(bench_only_exact_too_long 2 ARGS bench ${D}/charleston1.amc --frames 300000 --index exact
               STDERR "^error: --index: only exact chosen.*--force-exact")
motif_cli_test(bench_no_data 2 ARGS bench --data ${B}/does_not_exist --frames 5000
               STDERR "^error: no input files given and no shared data at")
motif_cli_test(bench_bad_file 2 ARGS bench ${B}/nan.bvh --frames 5000 STDERR "^error: [^\n]*nan.bvh:20: ")
motif_cli_test(bench_mixed_rigs 2 ARGS bench ${D}/131_02.bvh ${D}/charleston1.amc --frames 5000
               STDERR "^error: [^\n]*charleston1.amc: another skeleton")
# motif listen / replay: bad arguments.
motif_cli_test(listen_no_input 2 ARGS listen STDERR "^error: listen: give --vmc")
motif_cli_test(listen_both_inputs 2 ARGS listen --vmc 9000 --bvh-udp 9001 --skeleton ${D}/131_01.bvh STDERR "^error: .*excludes")
motif_cli_test(listen_bvh_without_skeleton 2 ARGS listen --bvh-udp 127.0.0.1:0 STDERR "^error: --bvh-udp needs --skeleton")
motif_cli_test(listen_bad_port 2 ARGS listen --vmc 127.0.0.1:99999 STDERR "^error: --vmc: bad address '127.0.0.1:99999': port 99999 is out of range")
motif_cli_test(listen_unbracketed_v6 2 ARGS listen --vmc ::1:9000 STDERR "^error: --vmc: bad address '::1:9000': an IPv6 address needs brackets")
motif_cli_test(listen_port_text 2 ARGS listen --vmc localhost:vmc STDERR "^error: --vmc: bad address .*not a number")
motif_cli_test(listen_bad_osc_out 2 ARGS listen --vmc 127.0.0.1:0 --osc-out 127.0.0.1 STDERR "^error: --osc-out: bad address '127.0.0.1': port '127.0.0.1' is not a number")
motif_cli_test(listen_osc_out_no_port 2 ARGS listen --vmc 127.0.0.1:0 --osc-out host: STDERR "^error: --osc-out: bad address 'host:': missing port")
motif_cli_test(listen_bad_fps 2 ARGS listen --vmc 127.0.0.1:0 --fps fast STDERR "^error: --fps: expected 'auto'")
motif_cli_test(listen_bad_epsilon 2 ARGS listen --vmc 127.0.0.1:0 --epsilon big STDERR "^error: --epsilon")
motif_cli_test(listen_bad_jsonl 2 ARGS listen --vmc 127.0.0.1:0 --jsonl /nonexistent/dir/e.jsonl STDERR "^error: --jsonl: /nonexistent/dir/e.jsonl: cannot open")
motif_cli_test(listen_missing_skeleton 2 ARGS listen --bvh-udp 127.0.0.1:0 --skeleton ${B}/does_not_exist.bvh STDERR "^error: [^\n]*does_not_exist.bvh")
motif_cli_test(listen_small_window 2 ARGS listen --vmc 127.0.0.1:0 --window 1 STDERR "^error: window must be at least")
motif_cli_test(listen_bad_prefix 2 ARGS listen --vmc 127.0.0.1:0 --osc-out 127.0.0.1:9 --osc-prefix motif STDERR "^error: --osc-out: OSC prefix")
motif_cli_test(listen_max_frames_text 2 ARGS listen --vmc 127.0.0.1:0 --max-frames many STDERR "^error: .*max-frames")
motif_cli_test(replay_no_format 2 ARGS replay ${D}/charleston1.amc --to 127.0.0.1:9 STDERR "^error: .*format")
motif_cli_test(replay_bad_format 2 ARGS replay ${D}/charleston1.amc --to 127.0.0.1:9 --format midi STDERR "^error: .*format")
motif_cli_test(replay_no_to 2 ARGS replay ${D}/charleston1.amc --format vmc STDERR "^error: replay: give exactly one of --to")
motif_cli_test(replay_bad_to 2 ARGS replay ${D}/charleston1.amc --format vmc --to 127.0.0.1:0 STDERR "^error: --to: bad address '127.0.0.1:0': port 0")
motif_cli_test(replay_bad_speed 2 ARGS replay ${D}/charleston1.amc --format vmc --to 127.0.0.1:9 --speed -2 STDERR "^error: .*speed")
motif_cli_test(replay_bare_bvh 2 ARGS replay ${D}/131_01.bvh --format bvh-text --bare --to 127.0.0.1:9 STDERR "^error: --bare is for --format vmc")
motif_cli_test(replay_bad_file 2 ARGS replay ${B}/nan.bvh --format vmc --to 127.0.0.1:9 STDERR "^error: [^\n]*nan.bvh:20: ")
motif_cli_test(replay_skeleton_out_vmc 2 ARGS replay ${D}/131_01.bvh --format vmc --to 127.0.0.1:9 --skeleton-out x.bvh STDERR "^error: --skeleton-out is for --format bvh-text")
# Replay to a port nobody listens on: UDP is fire-and-forget, so this succeeds.
motif_cli_test(replay_bvh_text_fast 0 ARGS replay ${D}/131_01.bvh --format bvh-text --to 127.0.0.1:9 --speed 0
               STDERR "sent 994 frames")

# Live end to end (loopback; needs liblo-tools' oscdump and oscsendfile).
find_program(OSCDUMP oscdump)
find_program(OSCSENDFILE oscsendfile)
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# gtest binaries that run the real `motif` binary.
function(motif_cli_gtest name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE motif::stream GTest::gtest_main nlohmann_json::nlohmann_json
                        motif_warnings motif_sanitize)
  target_compile_definitions(${name} PRIVATE MOTIF_BIN="$<TARGET_FILE:motif>"
                             MOTIF_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
  add_dependencies(${name} motif)
endfunction()
motif_cli_gtest(motif_live_cli_tests live_cli_test.cc)
if(OSCDUMP AND OSCSENDFILE)
  gtest_discover_tests(motif_live_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "cli;live" TIMEOUT 60)
else()
  message(STATUS "liblo-tools (oscdump, oscsendfile) not found: live CLI tests disabled")
endif()

# Faults and hostile input end to end (issue 15): kills, signals, non-UTF-8 text, hostile files.
motif_cli_gtest(motif_fault_cli_tests fault_cli_test.cc)
gtest_discover_tests(motif_fault_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "cli;fault" TIMEOUT 300)
