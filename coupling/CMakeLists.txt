# coupling/: the only place where the gas solver (cfd/) and LIGGGHTS (liggghts_fixes/) meet.
file(GLOB COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(coupling STATIC ${COUPLING_SOURCES})
target_link_libraries(coupling PUBLIC cfd cfddem_liggghts_fixes)
