# rectsample-render's tests (label "render"), included from ../CMakeLists.txt.
set(_rsr_data "${CMAKE_CURRENT_SOURCE_DIR}/tests/data")
set(_rsr_scenes "${CMAKE_CURRENT_SOURCE_DIR}/../scenes")
set(_rsr_bevy "${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/scenes/cornell_box_bevy/CornellBox.glb")
if(NOT EXISTS "${_rsr_bevy}")  # ../shared is not part of the repository: fall back on the bank
  set(_rsr_bevy "${CMAKE_CURRENT_SOURCE_DIR}/../scenes/cornell-ball-size16.gltf")
endif()
set(_rsr_dir "${CMAKE_CURRENT_BINARY_DIR}/test-output")
set(_rsr_small --width 48 --height 48)

function(rsr_compare_test name scene mode a_args b_args)
  add_test(NAME render.${name}
           COMMAND ${CMAKE_COMMAND} -DRENDER=$<TARGET_FILE:rectsample-render>
                   -DCOMPARE=$<TARGET_FILE:rectsample-render-compare> -DSCENE=${scene} -DDIR=${_rsr_dir}
                   -DNAME=${name} "-DA_ARGS=${a_args}" "-DB_ARGS=${b_args}" -DMODE=${mode}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_compare.cmake)
  set_tests_properties(render.${name} PROPERTIES LABELS render SKIP_REGULAR_EXPRESSION "SKIPPED")
endfunction()

# Two scenes rendered and compared: scene_a with a_args against scene_b with b_args; further
# arguments are test properties (e.g. PASS_REGULAR_EXPRESSION for a comparison that must fail).
function(rsr_pair_test name scene_a scene_b mode a_args b_args)
  cmake_parse_arguments(PARSE_ARGV 6 _pt "" "REL" "")
  add_test(NAME render.${name}
           COMMAND ${CMAKE_COMMAND} -DRENDER=$<TARGET_FILE:rectsample-render>
                   -DCOMPARE=$<TARGET_FILE:rectsample-render-compare> -DSCENE=${scene_a} -DSCENE_B=${scene_b}
                   -DDIR=${_rsr_dir} -DNAME=${name} "-DA_ARGS=${a_args}" "-DB_ARGS=${b_args}" -DMODE=${mode}
                   "-DREL=${_pt_REL}" -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_compare.cmake)
  set_tests_properties(render.${name} PROPERTIES LABELS render ${_pt_UNPARSED_ARGUMENTS})
endfunction()

function(rsr_fail_test name expect)  # remaining arguments: the renderer's arguments
  set(out "${_rsr_dir}/fail-${name}.exr")
  set(args ${ARGN})
  if("${ARGN}" MATCHES "NO_OUTPUT")
    list(REMOVE_ITEM args NO_OUTPUT)
    set(out "")
  else()
    list(APPEND args -o ${out})
  endif()
  add_test(NAME render.bad_input.${name}
           COMMAND ${CMAKE_COMMAND} -DRENDER=$<TARGET_FILE:rectsample-render> "-DARGS=${args}" "-DEXPECT=${expect}"
                   "-DOUT=${out}" -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_fail.cmake)
  set_tests_properties(render.bad_input.${name} PROPERTIES LABELS render)
endfunction()

# --- an unoccluded diffuse plane under one light == analytic.hpp's projected solid angle x L x albedo / pi
set(_ref --method exact-unoccluded)
set(_px ${_rsr_small} --spp 16 --seed 7)
rsr_compare_test(analytic.emissive.area "${_rsr_data}/plane_emissive.gltf" reference "${_px}" "${_px};${_ref}")
rsr_compare_test(analytic.emissive.area_mis "${_rsr_data}/plane_emissive.gltf" reference "${_px};--mis" "${_px};${_ref}")
rsr_compare_test(analytic.ext_lights_area.area "${_rsr_data}/plane_ext_lights_area.gltf" reference "${_px}" "${_px};${_ref}")
foreach(m sr sr-cos as as-progressive)
  rsr_compare_test(analytic.emissive.${m} "${_rsr_data}/plane_emissive.gltf" reference "${_px};--method;${m}" "${_px};${_ref}")
endforeach()

# --- glTF base colour = factor x texture x COLOR_0, the texture through its sampler (wrap modes,
#     magFilter) and KHR_texture_transform: noise-free renders against planes of plain factors
set(_exact "${_rsr_small};${_ref}")
rsr_pair_test(albedo.vertex_colors "${_rsr_data}/plane_vertex_colors.gltf" "${_rsr_data}/plane_emissive.gltf" close
              "${_exact}" "${_exact}")
rsr_pair_test(albedo.clamp_to_edge "${_rsr_data}/plane_texture_clamp.gltf" "${_rsr_data}/plane_albedo_b.gltf" close
              "${_exact}" "${_exact}")
rsr_pair_test(albedo.mirror_nearest "${_rsr_data}/plane_texture_mirror_nearest.gltf" "${_rsr_data}/plane_albedo_a.gltf"
              close "${_exact}" "${_exact}")
# ... and the comparison can fail: the mirrored, nearest lookup is not texel B
rsr_pair_test(albedo.mirror_nearest_is_not_b "${_rsr_data}/plane_texture_mirror_nearest.gltf"
              "${_rsr_data}/plane_albedo_b.gltf" close "${_exact}" "${_exact}"
              PASS_REGULAR_EXPRESSION "images differ \\(close\\)")

# --- emissive geometry that is not two triangles (emitters.cpp's planar pieces): a subdivided panel
#     is plane_emissive.gltf's rectangle light, a box in one primitive its six faces as separate
#     quads (exact-unoccluded sums the lights it found: a missed one changes the image, as the
#     last check shows), every face light-sampled correctly, and an L-shaped panel a warning
rsr_pair_test(emitters.subdivided_panel "${_rsr_data}/plane_emissive_subdivided.gltf" "${_rsr_data}/plane_emissive.gltf"
              close "${_exact}" "${_exact}")
rsr_pair_test(emitters.box "${_rsr_data}/plane_emissive_box.gltf" "${_rsr_data}/plane_emissive_box_faces.gltf" close
              "${_exact}" "${_exact}")
rsr_pair_test(emitters.box_is_not_the_panel "${_rsr_data}/plane_emissive_box.gltf" "${_rsr_data}/plane_emissive.gltf"
              close "${_exact}" "${_exact}" PASS_REGULAR_EXPRESSION "images differ \\(close\\)")
foreach(m sr as)
  rsr_compare_test(analytic.emissive_box.${m} "${_rsr_data}/plane_emissive_box.gltf" reference "${_px};--method;${m}" "${_px};${_ref}")
endforeach()
add_test(NAME render.emitters.l_shape_warns
         COMMAND rectsample-render "${_rsr_data}/plane_emissive_l_shape.gltf" -o "${_rsr_dir}/emitters-l.exr" --no-png
                 --width 8 --height 8 --spp 1)
set_tests_properties(render.emitters.l_shape_warns PROPERTIES LABELS render
                     PASS_REGULAR_EXPRESSION "'L light' primitive 0: emissive but not a rectangle \\(6 triangles\\)")
# ... and is light-sampled by area as a mesh (scene.hpp's mesh_emitter): the L facing down lights
#     the plane as its three cells as three rectangle lights do (independent seeds, within the
#     noise), with and without --mis, under both BRDFs; the L facing up (one-sided) lights nothing
set(_mesh ${_rsr_small} --spp 64 --method sr)
rsr_pair_test(emitters.l_mesh "${_rsr_data}/plane_emissive_l_down.gltf" "${_rsr_data}/plane_emissive_l_cells_down.gltf"
              agree "${_mesh};--seed;11" "${_mesh};--seed;12")
rsr_pair_test(emitters.l_mesh_mis "${_rsr_data}/plane_emissive_l_down.gltf" "${_rsr_data}/plane_emissive_l_cells_down.gltf"
              agree "${_mesh};--mis;--seed;13" "${_mesh};--seed;14")
rsr_pair_test(emitters.l_mesh_gltf_mis "${_rsr_data}/plane_emissive_l_down.gltf"
              "${_rsr_data}/plane_emissive_l_cells_down.gltf" agree "${_mesh};--brdf;gltf;--mis;--seed;15"
              "${_mesh};--brdf;gltf;--seed;16")
rsr_pair_test(emitters.l_mesh_is_not_the_l_up "${_rsr_data}/plane_emissive_l_down.gltf"
              "${_rsr_data}/plane_emissive_l_shape.gltf" agree "${_mesh};--seed;11" "${_mesh};--seed;12"
              PASS_REGULAR_EXPRESSION "images differ \\(agree\\)")

# --- emissive textures (x emissiveFactor x strength, sRGB): a 1x1 texture is the light with the
#     texel as its factor (same seed: equal up to rounding), a 2x1 NEAREST texture the light cut
#     into two lights of the two texels (independent seeds, within the noise), and not one texel
set(_tex --method sr ${_rsr_small} --spp 64)
rsr_pair_test(emissive_texture.constant "${_rsr_data}/plane_emissive_texture.gltf" "${_rsr_data}/plane_emissive_tinted.gltf"
              close "${_px};--method;sr" "${_px};--method;sr")
rsr_pair_test(emissive_texture.halves "${_rsr_data}/plane_emissive_texture_halves.gltf"
              "${_rsr_data}/plane_emissive_halves.gltf" agree "${_tex};--seed;5" "${_tex};--seed;6")
rsr_pair_test(emissive_texture.subdivided "${_rsr_data}/plane_emissive_texture_subdivided.gltf"
              "${_rsr_data}/plane_emissive_halves.gltf" agree "${_tex};--seed;7" "${_tex};--seed;8")
rsr_pair_test(emissive_texture.halves_are_not_one_texel "${_rsr_data}/plane_emissive_texture_halves.gltf"
              "${_rsr_data}/plane_emissive_texture.gltf" agree "${_tex};--seed;5" "${_tex};--seed;6"
              PASS_REGULAR_EXPRESSION "images differ \\(agree\\)")

# --- accessors in other forms: sparse (over a base and over zeros) and KHR_mesh_quantization's
#     integer positions give plane_emissive.gltf's scene exactly
rsr_pair_test(accessors.sparse "${_rsr_data}/plane_sparse.gltf" "${_rsr_data}/plane_emissive.gltf" close
              "${_exact}" "${_exact}")
rsr_pair_test(accessors.quantized "${_rsr_data}/plane_quantized.gltf" "${_rsr_data}/plane_emissive.gltf" close
              "${_exact}" "${_exact}")

# --- an orthographic glTF camera (half extents xmag, ymag): used, not ignored, and the plane under it
#     against exact-unoccluded (its convention against Mitsuba 3: integrations/mitsuba3's reference suite)
rsr_compare_test(analytic.orthographic.sr "${_rsr_data}/plane_emissive_ortho.gltf" reference "${_px};--method;sr" "${_px};${_ref}")
add_test(NAME render.camera.orthographic_used
         COMMAND rectsample-render "${_rsr_data}/plane_emissive_ortho.gltf" -o "${_rsr_dir}/ortho.exr" --no-png
                 --width 8 --height 6 --spp 1)
set_tests_properties(render.camera.orthographic_used PROPERTIES LABELS render FAIL_REGULAR_EXPRESSION "warning")

# --- glTF alphaMode as coverage, for camera, shadow and BSDF rays: MASK through a texture's alpha
#     cuts a screen in half (= the half screen alone; != the opaque screen), BLEND with alpha 0 is no
#     screen and with alpha 1 the opaque one (bit-identical), BLEND's hashed coverage is the same
#     for any thread count (Mitsuba 3 checks alpha 0.5: the reference suite)
set(_alpha ${_tex};--seed;3)
rsr_pair_test(alpha.mask_cutout "${_rsr_data}/plane_alpha_mask.gltf" "${_rsr_data}/plane_alpha_half.gltf" agree
              "${_tex};--seed;5" "${_tex};--seed;6")
rsr_pair_test(alpha.mask_is_not_opaque "${_rsr_data}/plane_alpha_mask.gltf" "${_rsr_data}/plane_alpha_opaque.gltf" agree
              "${_tex};--seed;5" "${_tex};--seed;6" PASS_REGULAR_EXPRESSION "images differ \\(agree\\)")
rsr_pair_test(alpha.blend0_is_no_screen "${_rsr_data}/plane_alpha_blend0.gltf" "${_rsr_data}/plane_emissive.gltf" same
              "${_alpha}" "${_alpha}")
rsr_pair_test(alpha.blend1_is_opaque "${_rsr_data}/plane_alpha_blend1.gltf" "${_rsr_data}/plane_alpha_opaque.gltf" same
              "${_alpha}" "${_alpha}")
rsr_pair_test(alpha.blend_threads "${_rsr_data}/plane_alpha_blend05.gltf" "${_rsr_data}/plane_alpha_blend05.gltf" same
              "${_alpha};--threads;1" "${_alpha};--threads;2")

# --- normal maps (linear, tangent space: +X along u, +Y up the image; the TANGENT attribute's
#     handedness when given): a constant texel is the plane with that normal as its NORMAL
#     (noise-free; 1e-4: the two normals are rounded differently), with and without TANGENT
rsr_pair_test(normal_map.derivatives "${_rsr_data}/plane_normalmap.gltf" "${_rsr_data}/plane_normal_tilted.gltf" close
              "${_exact}" "${_exact}" REL 1e-4)
rsr_pair_test(normal_map.tangent "${_rsr_data}/plane_normalmap_tangent.gltf" "${_rsr_data}/plane_normal_tilted_tangent.gltf"
              close "${_exact}" "${_exact}" REL 1e-4)
rsr_pair_test(normal_map.handedness_matters "${_rsr_data}/plane_normalmap.gltf" "${_rsr_data}/plane_normalmap_tangent.gltf"
              close "${_exact}" "${_exact}" REL 1e-4 PASS_REGULAR_EXPRESSION "images differ \\(close\\)")

# --- KHR_lights_punctual: point, spot and directional lights over an unoccluded plane are
#     noise-free, so the render equals exact-unoccluded's sum of f I cos / d^2 (E cos) at the same
#     seed (1e-5), under both BRDFs; plane_punctual.gltf's point light beside the rectangle light is
#     rendered (the image is not the rectangle light's alone). Shadows: against Mitsuba 3 (reference suite).
rsr_compare_test(punctual.exact "${_rsr_data}/plane_punctual_lights.gltf" close "${_px};--method;sr" "${_px};${_ref}")
rsr_compare_test(punctual.exact_gltf "${_rsr_data}/plane_punctual_lights.gltf" close "${_px};--method;sr;--brdf;gltf"
                 "${_px};${_ref};--brdf;gltf")
rsr_pair_test(punctual.is_rendered "${_rsr_data}/plane_punctual.gltf" "${_rsr_data}/plane_emissive.gltf" agree
              "${_mesh};--seed;21" "${_mesh};--seed;22" PASS_REGULAR_EXPRESSION "images differ \\(agree\\)")

# --- unbiased methods agree (independent seeds; per-pixel standard errors from the renders)
set(_bank "${_rsr_scenes}/cornell-ball-size16.gltf")
rsr_compare_test(agree.area_counts "${_bank}" agree "${_rsr_small};--spp;16;--light-samples;4;--seed;1"
                 "${_rsr_small};--spp;16;--light-samples;64;--seed;2")
rsr_compare_test(agree.area_mis "${_bank}" agree "${_rsr_small};--spp;16;--seed;3" "${_rsr_small};--spp;16;--seed;4;--mis")
foreach(m sr sr-cos as as-progressive)
  rsr_compare_test(agree.area_${m} "${_bank}" agree "${_rsr_small};--spp;16;--seed;5"
                   "${_rsr_small};--spp;16;--seed;6;--method;${m}")
endforeach()

# --- every method renders every kind of light of the bank (AA and sr-nofix are biased by design:
#     they are only run here, through the same driver against themselves at another thread count)
foreach(m area aa aa-memo as as-progressive sr sr-nofix sr-cos)
  rsr_compare_test(smoke.${m} "${_rsr_scenes}/cornell-ball-tiny.gltf" same "--width;24;--height;24;--method;${m};--threads;1"
                   "--width;24;--height;24;--method;${m};--threads;2")
endforeach()

# --- determinism: same seed, same image, whatever the thread count
rsr_compare_test(determinism.threads "${_rsr_bevy}" same "${_rsr_small};--spp;4;--seed;9;--mis;--threads;1"
                 "${_rsr_small};--spp;4;--seed;9;--mis;--threads;2")

# --- bad input: a clear message, a non-zero exit, no crash, existing outputs untouched
rsr_fail_test(missing_file "cannot open file" "${_rsr_data}/does-not-exist.glb")
rsr_fail_test(truncated_glb "not a valid glTF" "${_rsr_data}/truncated.glb")
rsr_fail_test(malformed_gltf "not a valid glTF.*parse error" "${_rsr_data}/malformed.gltf")
rsr_fail_test(missing_buffer "missing.bin" "${_rsr_data}/missing_buffer.gltf")
rsr_fail_test(accessor_out_of_range "accessor #0.*elements need" "${_rsr_data}/bad_accessor.gltf")
rsr_fail_test(nan_vertices "NaN or infinite position" "${_rsr_data}/nan_vertices.gltf")
rsr_fail_test(sparse_index_out_of_range "accessor #0.*sparse index 7 out of range" "${_rsr_data}/bad_sparse.gltf")
rsr_fail_test(zero_area_emitter "'flat light'.*zero area" "${_rsr_data}/zero_area_emitter.gltf")
rsr_fail_test(nonplanar_emitter "'bent light'.*not coplanar" "${_rsr_data}/nonplanar_emitter.gltf")
rsr_fail_test(bad_spot_cone "punctual 0.*spot cone angles need 0 <= innerConeAngle < outerConeAngle" "${_rsr_data}/bad_spot.gltf")
rsr_fail_test(unwritable_output "cannot write there" NO_OUTPUT "${_rsr_data}/plane_emissive.gltf" -o
              "${_rsr_dir}/no-such-dir/out.exr")
rsr_fail_test(unknown_method "--method bogus: unknown method" "${_rsr_data}/plane_emissive.gltf" --method bogus)
rsr_fail_test(bad_number "--spp: expected an integer" "${_rsr_data}/plane_emissive.gltf" --spp 0)
rsr_fail_test(camera_out_of_range "--camera 3: the scene has 1 camera" "${_rsr_data}/plane_emissive.gltf" --camera 3)
rsr_fail_test(output_not_exr "must end in .exr" NO_OUTPUT "${_rsr_data}/plane_emissive.gltf" -o "${_rsr_dir}/x.png")

# --- units: plane_emissive.gltf under a root node scaled by 1e10 and 1e-10 renders the same image
#     (same seed, every value within 1e-5 relative; measured: 7e-7 at worst). Before 2026-12-17
#     the float cross products of the triangle normals overflowed at 1e10 (a black image) and
#     as-progressive's densities left the range of float beyond 1e7 and below 1e-8
foreach(_m sr sr-cos as as-progressive aa area)
  foreach(_k 1e10 1e-10)
    rsr_pair_test(units.${_m}.${_k} "${_rsr_data}/plane_emissive_scaled_${_k}.gltf" "${_rsr_data}/plane_emissive.gltf"
                  close "${_px};--method;${_m}" "${_px};--method;${_m}")
  endforeach()
endforeach()

# --- --brdf gltf (glTF 2.0 metallic-roughness, brdf.hpp): light sampling alone and with --mis's
#     BSDF samples against the noise-free quadrature reference (exact-unoccluded under --brdf
#     gltf: composite Gauss-Legendre, 32 x 32 nodes, within 1.2e-7 relative of 64 x 64), on a
#     glossy dielectric and a coloured metal whose reflection of the light is in view; the
#     metallicRoughnessTexture against the same factors; the glossy image is not the Lambertian
#     one (a comparison that must fail); the default stays Lambertian
set(_gltf --brdf gltf)
foreach(_sc glossy metal)
  foreach(_m area sr sr-cos as-progressive)
    rsr_compare_test(gltf.${_sc}.${_m} "${_rsr_data}/plane_${_sc}.gltf" reference "${_px};${_gltf};--method;${_m}"
                     "${_px};${_gltf};${_ref}")
  endforeach()
  foreach(_m area sr)
    rsr_compare_test(gltf.${_sc}.${_m}_mis "${_rsr_data}/plane_${_sc}.gltf" reference
                     "${_px};${_gltf};--method;${_m};--mis" "${_px};${_gltf};${_ref}")
  endforeach()
endforeach()
rsr_pair_test(gltf.metallic_roughness_texture "${_rsr_data}/plane_metal_texture.gltf" "${_rsr_data}/plane_metal.gltf"
              close "${_exact};${_gltf}" "${_exact};${_gltf}")
rsr_pair_test(gltf.glossy_is_not_lambertian "${_rsr_data}/plane_glossy.gltf" "${_rsr_data}/plane_glossy.gltf" reference
              "${_px};${_gltf};--method;sr" "${_px};${_ref}" PASS_REGULAR_EXPRESSION "images differ \\(reference\\)")
rsr_pair_test(gltf.default_is_lambert "${_rsr_data}/plane_glossy.gltf" "${_rsr_data}/plane_glossy.gltf" same
              "${_px};--method;sr" "${_px};--method;sr;--brdf;lambert")
rsr_fail_test(unknown_brdf "--brdf: expected lambert or gltf, got 'ggx'" "${_rsr_data}/plane_glossy.gltf" --brdf ggx)
rsr_fail_test(bad_metallic_roughness_texture "metallicRoughnessTexture: texture index 7 out of range"
              "${_rsr_data}/bad_mr_texture.gltf" --brdf gltf)
