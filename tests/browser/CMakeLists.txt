# SPDX-License-Identifier: MIT
# Real headless Chromium (Debian's) driven by playwright-core from npm (scripts/install-deps.sh).
add_test(NAME browser.report_pages
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.sh $<TARGET_FILE:ecvgrasp>
                 ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(browser.report_pages PROPERTIES TIMEOUT 900)
add_test(NAME browser.compare
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_compare_test.sh $<TARGET_FILE:ecvgrasp>
                 ${CMAKE_CURRENT_BINARY_DIR}/scratch-compare)
set_tests_properties(browser.compare PROPERTIES TIMEOUT 600)
