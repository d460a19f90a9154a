pushgrasp_add_test(detect_test SOURCES detect_test.cc DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(detect_test PRIVATE PUSHGRASP_CLI="$<TARGET_FILE:pushgrasp>")
add_dependencies(detect_test pushgrasp)
