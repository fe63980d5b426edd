# SPDX-License-Identifier: MIT
# Renders the report of the bundled samples in headless Chromium and checks it:
#   cmake -DMOTIF=motif -DDATA=tests/data -DOUT=dir [-DSCREENSHOT_COPY=png] -P report_browser.cmake
# - no console errors, and the page's self-check (written into the DOM) passes;
# - as many group cards and occurrence bars in the DOM as the JSON has groups and occurrences;
# - the stick-figure canvas is not blank and changes between two animation frames (the
#   self-check's pixel hashes), and two screenshots taken at different times differ;
# - the page references nothing outside itself and loads with the network disabled.
# Skips (SKIP_REGULAR_EXPRESSION) where chromium is absent, except in CI (CI=true), which fails.
find_program(CHROMIUM NAMES chromium chromium-browser google-chrome)
if(NOT CHROMIUM)
  if("$ENV{CI}" STREQUAL "true")
    message(FATAL_ERROR "chromium is required in CI but was not found (scripts/install-deps.sh installs it)")
  endif()
  message("SKIPPED: chromium not found (apt-get install chromium): browser test of the report skipped")
  return()
endif()

get_filename_component(OUT "${OUT}" ABSOLUTE)  # file:// URLs need absolute paths
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
set(page "${OUT}/report.html")
execute_process(COMMAND "${MOTIF}" report "${DATA}/charleston1.amc" "${DATA}/charleston2.amc"
                        -o "${page}" --json "${OUT}/mine.json"
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "motif report failed (${code}):\n${out}\n${err}")
endif()

# What the page must show, from the JSON document.
file(READ "${OUT}/mine.json" doc)
string(JSON groups LENGTH "${doc}" groups)
set(occurrences 0)
if(groups GREATER 0)
  math(EXPR last "${groups} - 1")
  foreach(g RANGE ${last})
    string(JSON n ERROR_VARIABLE none LENGTH "${doc}" groups ${g} occurrences)
    if(none)
      string(JSON n LENGTH "${doc}" groups ${g} instances)
    endif()
    math(EXPR occurrences "${occurrences} + ${n}")
  endforeach()
endif()
if(groups LESS 1)
  message(FATAL_ERROR "the bundled samples gave no group: nothing to check")
endif()

# Self-contained: no URL, no external script, style sheet or image.
file(READ "${page}" html)
foreach(pattern "https?://" "<script[^>]* src=" "<link[^>]* href=" "<img[^>]* src=" "@import" "url\\(")
  if(html MATCHES "${pattern}")
    message(FATAL_ERROR "the page refers to an external resource (${pattern})")
  endif()
endforeach()

# Network disabled: no host resolves and every connection goes to a closed local port.
set(browser "${CHROMIUM}" --headless --disable-gpu --no-sandbox --no-first-run --disable-extensions
    --disable-background-networking --disable-sync --user-data-dir=${OUT}/profile
    "--host-resolver-rules=MAP * ~NOTFOUND" --proxy-server=127.0.0.1:9 --hide-scrollbars
    --enable-logging=stderr --v=0)
execute_process(COMMAND ${browser} --virtual-time-budget=5000 --window-size=1280,1640 --dump-dom "file://${page}"
                RESULT_VARIABLE code OUTPUT_VARIABLE dom ERROR_VARIABLE log TIMEOUT 120)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "chromium failed (${code}):\n${log}")
endif()
file(WRITE "${OUT}/dom.html" "${dom}")
file(WRITE "${OUT}/chromium.log" "${log}")
string(REGEX MATCHALL "[^\n]*:CONSOLE[^\n]*" console "${log}")
if(console)
  message(FATAL_ERROR "the page wrote to the console:\n${console}")
endif()

if(NOT dom MATCHES "<pre id=\"motif-selfcheck\"[^>]*>([^<]*)</pre>")
  message(FATAL_ERROR "no self-check in the rendered DOM (did the script run?); see ${OUT}/dom.html")
endif()
set(check "${CMAKE_MATCH_1}")
string(REPLACE "&quot;" "\"" check "${check}")
string(REPLACE "&amp;" "&" check "${check}")
message("self-check: ${check}")
string(JSON status GET "${check}" status)
string(JSON errors GET "${check}" errors)
string(JSON resources GET "${check}" resources)
if(NOT status STREQUAL "ok")
  message(FATAL_ERROR "the page's self-check says '${status}' (errors: ${errors})")
endif()
string(JSON changed GET "${check}" canvas changed)
string(JSON ink GET "${check}" canvas ink)
if(NOT changed OR ink LESS 100)
  message(FATAL_ERROR "the stick figure is blank or does not move (changed ${changed}, ${ink} pixels drawn)")
endif()
if(NOT resources EQUAL 0)
  message(FATAL_ERROR "the page fetched ${resources} resources")
endif()

string(REGEX MATCHALL "class=\"group-card[\" ]" cards "${dom}")
string(REGEX MATCHALL "class=\"occ-bar[\" ]" bars "${dom}")
list(LENGTH cards ncards)
list(LENGTH bars nbars)
if(NOT ncards EQUAL groups OR NOT nbars EQUAL occurrences)
  message(FATAL_ERROR "DOM: ${ncards} cards and ${nbars} bars; JSON: ${groups} groups and ${occurrences} occurrences")
endif()

# Two screenshots at different moments of the animation must differ. Under load the browser may
# spend a short budget before the first animated frame, so the later shot is retried further on.
function(shot name budget)
  execute_process(COMMAND ${browser} --virtual-time-budget=${budget} --window-size=1280,1640
                          --screenshot=${OUT}/${name}.png "file://${page}"
                  RESULT_VARIABLE code OUTPUT_QUIET ERROR_VARIABLE log TIMEOUT 120)
  if(NOT code EQUAL 0 OR NOT EXISTS "${OUT}/${name}.png")
    message(FATAL_ERROR "chromium --screenshot failed (${code}):\n${log}")
  endif()
  file(SHA256 "${OUT}/${name}.png" h)
  set(hash_${name} ${h} PARENT_SCOPE)
endfunction()
shot(a 1500)
foreach(budget 2300 3900 6100)
  shot(b ${budget})
  if(NOT hash_a STREQUAL hash_b)
    break()
  endif()
endforeach()
if(hash_a STREQUAL hash_b)
  message(FATAL_ERROR "screenshots 0.8, 2.4 and 4.6 s after the first are identical: the figures do not animate")
endif()
message("report: ${groups} groups, ${occurrences} occurrences, screenshots ${OUT}/a.png and b.png")
if(SCREENSHOT_COPY)
  file(COPY_FILE "${OUT}/a.png" "${SCREENSHOT_COPY}")
  message("copied to ${SCREENSHOT_COPY}")
endif()
