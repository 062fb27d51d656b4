# The web viewer (web/, docs/web.md) in real headless Chromium: every bundled sample in every
# curved geometry against curvify-view's image of the same file and camera (samples.mjs), the
# features the samples lack in a scene the test writes, plus glTF sample models from
# ../shared/assets when present (features.mjs), and the viewer as a user meets it
# (interaction.mjs). run.sh installs web/'s npm packages with
# npm ci and exits 77 (skipped, with the reason) without node, npm, Chromium or the packages.
# Not in the sanitizer build: what they test is JavaScript in the browser, the same in both
# builds, and the tools they call have their own tests there.
if(NOT TARGET curvify OR NOT TARGET curvify-view OR NOT TARGET curvify-samples OR CURVIFY_SANITIZE)
  return()
endif()
set(run bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)
foreach(sample lattice lego museum space)
  add_test(NAME WebViewer.MatchesCurvifyView.${sample}
           COMMAND ${run} samples.mjs --sample ${sample} --curvify $<TARGET_FILE:curvify>
                   --view $<TARGET_FILE:curvify-view> --work ${CMAKE_CURRENT_BINARY_DIR}/${sample})
  set_tests_properties(WebViewer.MatchesCurvifyView.${sample} PROPERTIES
                       SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS web)
endforeach()
add_test(NAME WebViewer.MatchesCurvifyView.features
         COMMAND ${run} features.mjs --curvify $<TARGET_FILE:curvify> --view $<TARGET_FILE:curvify-view>
                 --samples $<TARGET_FILE:curvify-samples>
                 --work ${CMAKE_CURRENT_BINARY_DIR}/features --assets ${CURVIFY_SHARED_ASSETS})
set_tests_properties(WebViewer.MatchesCurvifyView.features PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 1800 LABELS web)
add_test(NAME WebViewer.Interaction
         COMMAND ${run} interaction.mjs --curvify $<TARGET_FILE:curvify>
                 --samples $<TARGET_FILE:curvify-samples>
                 --work ${CMAKE_CURRENT_BINARY_DIR}/interaction)
set_tests_properties(WebViewer.Interaction PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS web)
# three.js's meshopt decoder loads --meshopt output to the same pixels as plain output.
add_test(NAME WebViewer.LoadsMeshopt
         COMMAND ${run} meshopt.mjs --curvify $<TARGET_FILE:curvify>
                 --work ${CMAKE_CURRENT_BINARY_DIR}/meshopt)
set_tests_properties(WebViewer.LoadsMeshopt PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS web)
# Node alone, no browser: the web viewer's GLSL against curvify-view's (the shared math the
# same text) and its animation sampling on hand-computed cases.
find_program(CURVIFY_NODE node)
if(CURVIFY_NODE)
  add_test(NAME WebViewer.ShadersInStep
           COMMAND ${CURVIFY_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/shaders.mjs)
  add_test(NAME WebViewer.Animation
           COMMAND ${CURVIFY_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/animation.mjs)
  set_tests_properties(WebViewer.ShadersInStep WebViewer.Animation PROPERTIES LABELS web)
endif()
