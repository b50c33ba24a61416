# The conformance suite against Mesa's OpenGL (issue 3): our images vs llvmpipe's, and vs an independent
# double-precision evaluation of the equation. Failing scenes leave ours.png, mesa.png and diff.png in
# ${PROJECT_BINARY_DIR}/conformance-failures/<scene>_<mode>/.
add_executable(phong_conformance
  image_compare.cpp
  oracle_instance.cpp
  scenes.cpp
  test_conformance.cpp
  test_analytic.cpp
  test_determinism.cpp
  test_simd_targets.cpp
  test_oracle_textures.cpp
  test_multisample_scanline.cpp
  test_texture_precision.cpp
  test_pytorch3d_cow.cpp
  test_multisample.cpp
  test_geometry_outputs.cpp
  test_lighting_models.cpp)
target_include_directories(phong_conformance PRIVATE ${PROJECT_SOURCE_DIR}/src)  # lighting::quantize
target_link_libraries(phong_conformance PRIVATE phong_gl_oracle phong_lib GTest::gtest_main)
target_compile_definitions(phong_conformance PRIVATE
  PHONG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  PHONG_CONFORMANCE_OUT="${PROJECT_BINARY_DIR}/conformance-failures")
# Sweeps (make test, not make check): the GL reference's own limits, every SIMD target, every thread count,
# the AOVs over the whole matrix, the tiled multisampler against the scanline one, the 70k-triangle helmet.
phong_add_gtest_shards(phong_conformance 8 LABELS conformance SWEEP_SHARDS 2
  SWEEPS "GlReferenceLimits.*:GeometryOutputs.EqualRenderAovsOverTheConformanceMatrix:Determinism.*:SimdTargets.*:*TiledEqualsTheScanlineReference*:*damaged_helmet*")
