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
add_library(pnpkit_shared SHARED $<TARGET_OBJECTS:pnpkit_objects>)
add_library(pnpkit_static STATIC $<TARGET_OBJECTS:pnpkit_objects>)
foreach(lib pnpkit_shared pnpkit_static)
  target_include_directories(${lib} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${lib} PUBLIC Eigen3::Eigen)
  target_compile_definitions(${lib} PUBLIC EIGEN_DONT_VECTORIZE)
  set_target_properties(${lib} PROPERTIES OUTPUT_NAME pnpkit)
endforeach()
set_target_properties(pnpkit_shared PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
add_library(pnpkit::pnpkit ALIAS pnpkit_shared)
add_library(pnpkit::static ALIAS pnpkit_static)
