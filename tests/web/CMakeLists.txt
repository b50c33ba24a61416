# Issue 21: the web page in headless Chromium (page_test.py): the canvas, phong.set, a slider, explain and a
# click, lights dragged on the image, touch gestures, a course scene, mesh files given to the page (a large one
# parsed in the worker while frames are timed), hostile scene files (refused in the worker, frames timed), a
# broken file and the #scene= link, each against the command line's output for the same scene file; it writes
# docs/web.png when the shot's pixels differ from the file's (a run leaves the tree clean). Needs the page built
# (`make web`: build/web; `make check` and `make test` build it first) and Debian's chromium, chromium-driver
# and python3-selenium; fails, never skips, when any of them is missing or the browser cannot start. About 25 s.
set(PHONG_WEB_SITE ${PROJECT_BINARY_DIR}/web CACHE PATH "The page built by `make web`, for the web test")
add_test(NAME web.page
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/page_test.py ${PHONG_WEB_SITE} ${PHONG_TEST_CLI}
                 ${CMAKE_CURRENT_BINARY_DIR}/page)
set_tests_properties(web.page PROPERTIES LABELS web TIMEOUT 300 PROCESSORS 2)
