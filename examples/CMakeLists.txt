# Small narrated programs that use libmcswarm the way a researcher would.
add_executable(hello_swarm hello_swarm.cpp)
target_link_libraries(hello_swarm PRIVATE mcswarm)
