# The mcswarm command-line program: one file per subcommand (command_*.cpp), each registering itself
# with CLI11; cli_app.cpp assembles and runs them, main.cpp only calls it. No simulation logic lives
# here. Everything but main.cpp is an object library, so that the fuzz harness of the command line
# (fuzz/) links the very same app; an object library keeps every command's self-registration.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
include(${PROJECT_SOURCE_DIR}/cmake/viewer_assets.cmake)
list(REMOVE_ITEM _sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(mcswarm_cli_objects OBJECT ${_sources} ${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp)
target_link_libraries(mcswarm_cli_objects PUBLIC mcswarm CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(mcswarm_cli_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mcswarm_cli_objects PRIVATE MCSWARM_SOURCE_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
                                                       MCSWARM_SOURCE_VIEWER_DIR="${PROJECT_SOURCE_DIR}/viewer")

add_executable(mcswarm_cli main.cpp)
set_target_properties(mcswarm_cli PROPERTIES OUTPUT_NAME mcswarm)
target_link_libraries(mcswarm_cli PRIVATE mcswarm_cli_objects)
