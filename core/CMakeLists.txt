# One step of the pipeline per file; see README.md ("Where things are").
set(PNPKIT_SOURCES
  src/status.cpp
  src/normalize.cpp
  src/classify.cpp
  src/quartic.cpp
  src/polish_depths.cpp
  src/p3p_depth_ratio.cpp
  src/p3p_poses.cpp
  src/depth_ratio_system.cpp
  src/coplanar.cpp
  src/collinear_family.cpp
  src/dlt.cpp
  src/refine_pose.cpp
  src/ransac.cpp
  src/mirror_pair.cpp
  src/conversions.cpp
  src/assemble.cpp
  src/solution_count_atlas.cpp
  src/solve.cpp
  src/solve_pnp.cpp
  src/theorem3.cpp
  src/c_api.cpp
)

add_library(pnpkit_objects OBJECT ${PNPKIT_SOURCES})
target_include_directories(pnpkit_objects
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pnpkit_objects PUBLIC Eigen3::Eigen)
target_compile_options(pnpkit_objects PRIVATE ${PNPKIT_WARNINGS} -ffp-contract=off)
# Native and wasm must give the same numbers. Eigen's SSE2 kernels sum in another order than its
# scalar code (what the wasm build runs), so native runs the scalar code too: it measured no
# slower on P3P. PUBLIC, because the C++ API passes Eigen types, whose layout this changes.
target_compile_definitions(pnpkit_objects PUBLIC EIGEN_DONT_VECTORIZE)
target_compile_definitions(pnpkit_objects PRIVATE PNPKIT_BUILDING)
set_target_properties(pnpkit_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

# The shared library exports the C ABI only; the static one also serves C++ users and the tests.
# Both are built from the objects above and compile nothing themselves, so what they declare here
# is only what their users need.
add_library(pnpkit_shared SHARED $<TARGET_OBJECTS:pnpkit_objects>)
add_library(pnpkit_static STATIC $<TARGET_OBJECTS:pnpkit_objects>)
foreach(lib pnpkit_shared pnpkit_static)
  target_include_directories(${lib} INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${lib} PROPERTIES OUTPUT_NAME pnpkit)
endforeach()
# The C ABI (pnpkit.h) uses no Eigen type, so users of the shared library need no Eigen. The C++
# API (pnpkit.hpp, static library only) passes Eigen types, built with EIGEN_DONT_VECTORIZE.
target_link_libraries(pnpkit_static INTERFACE Eigen3::Eigen)
target_compile_definitions(pnpkit_static INTERFACE EIGEN_DONT_VECTORIZE)
set_target_properties(pnpkit_shared PROPERTIES
  EXPORT_NAME pnpkit
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
set_target_properties(pnpkit_static PROPERTIES EXPORT_NAME static)
add_library(pnpkit::pnpkit ALIAS pnpkit_shared)
add_library(pnpkit::static ALIAS pnpkit_static)

if(PNPKIT_INSTALL)
  install(TARGETS pnpkit_shared EXPORT pnpkitTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS pnpkit_static EXPORT pnpkitStaticTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/pnpkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
endif()
