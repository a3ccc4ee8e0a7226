# The mcswarm command-line program: one file per subcommand (command_*.cpp), each registering itself
# with CLI11 in main.cpp. No simulation logic lives here.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
include(${PROJECT_SOURCE_DIR}/cmake/viewer_assets.cmake)
add_executable(mcswarm_cli ${_sources} ${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp)
set_target_properties(mcswarm_cli PROPERTIES OUTPUT_NAME mcswarm)
target_include_directories(mcswarm_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcswarm_cli PRIVATE mcswarm CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(mcswarm_cli PRIVATE MCSWARM_SOURCE_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
                                               MCSWARM_SOURCE_VIEWER_DIR="${PROJECT_SOURCE_DIR}/viewer")
