# The orslam CLI: main.cpp plus one cmd_<name>.cpp per subcommand, each of which
# registers itself with the CommandRegistry (see command.h). New subcommands only
# add a file here.
file(GLOB ORSLAM_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(orslam main.cpp command.cpp ${ORSLAM_COMMAND_SOURCES})
get_property(orslam_modules GLOBAL PROPERTY ORSLAM_MODULES)
target_link_libraries(orslam PRIVATE ${orslam_modules} CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json
                      orslam_warnings)
target_include_directories(orslam PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(orslam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
