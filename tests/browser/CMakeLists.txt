# The page of `voxnav view` in headless Chromium, driven over the DevTools Protocol (a pipe): test
# names Browser.*, skipped when Chromium is not installed (CHROMIUM, or chromium in PATH).
voxnav_add_test(test_browser
  SOURCES cdp_client.cpp test_browser_view.cpp
  DEPS voxnav::core voxnav::io nlohmann_json::nlohmann_json)
target_compile_definitions(test_browser PRIVATE VOXNAV_EXE="$<TARGET_FILE:voxnav>")
add_dependencies(test_browser voxnav)
