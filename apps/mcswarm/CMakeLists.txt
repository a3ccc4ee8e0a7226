# The mcswarm command-line program: one file per subcommand (command_*.cpp), each registering itself
# with CLI11; cli_app.cpp assembles and runs them, main.cpp only calls it. No simulation logic lives
# here. Everything but main.cpp is an object library, so that the fuzz harness of the command line
# (fuzz/) links the very same app; an object library keeps every command's self-registration.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
include(${PROJECT_SOURCE_DIR}/cmake/viewer_assets.cmake)
list(REMOVE_ITEM _sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
if(NOT MCSWARM_HAVE_MPI)
  list(REMOVE_ITEM _sources ${CMAKE_CURRENT_SOURCE_DIR}/mpi_module.cpp)  # loads the MPI module below
endif()
add_library(mcswarm_cli_objects OBJECT ${_sources} ${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp)
target_link_libraries(mcswarm_cli_objects PUBLIC mcswarm CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(mcswarm_cli_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mcswarm_cli_objects PRIVATE MCSWARM_SOURCE_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
                                                       MCSWARM_SOURCE_VIEWER_DIR="${PROJECT_SOURCE_DIR}/viewer")

add_executable(mcswarm_cli main.cpp)
set_target_properties(mcswarm_cli PROPERTIES OUTPUT_NAME mcswarm)
target_link_libraries(mcswarm_cli PRIVATE mcswarm_cli_objects)
if(MCSWARM_HAVE_MPI)
  # The MPI study (src/mcswarm/mpi) is a module next to the program, which loads it only for
  # `sweep --mpi` (mpi_module.cpp): every other command runs without OpenMPI's seven libraries
  # (about 1 MB of a run's memory, and their start-up). The module holds its own copy of the library
  # it uses, as the Python module does, so the program needs to export nothing.
  file(GLOB _mpi_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/mcswarm/mpi/*.cpp)
  add_library(mcswarm_mpi MODULE ${_mpi_sources})
  target_link_libraries(mcswarm_mpi PRIVATE mcswarm MPI::MPI_CXX)
  set_target_properties(mcswarm_mpi PROPERTIES PREFIX "" OUTPUT_NAME mcswarm-mpi
                                               LIBRARY_OUTPUT_DIRECTORY $<TARGET_FILE_DIR:mcswarm_cli>)
  target_compile_definitions(mcswarm_cli_objects PUBLIC MCSWARM_HAVE_MPI=1
                                                        MCSWARM_MPI_MODULE="$<TARGET_FILE_NAME:mcswarm_mpi>")
  target_link_libraries(mcswarm_cli_objects PUBLIC ${CMAKE_DL_LIBS})
  add_dependencies(mcswarm_cli mcswarm_mpi)
endif()
