# Exports (C3D, glTF) checked by independent Python readers, and the browser viewer
# (client/web) in headless Chromium. Debian's python3 has numpy (deploy/install-deps.sh);
# a pyenv or venv python3 earlier on PATH may not, so prefer /usr/bin/python3.
find_program(LIPCART_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT LIPCART_SYSTEM_PYTHON3)
  find_program(LIPCART_SYSTEM_PYTHON3 python3 REQUIRED)
endif()

add_test(NAME Exports.C3dAndGltfMatchTheTrcAndCsvInIndependentReaders
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exports_test.sh $<TARGET_FILE:lipcart>
                 ${PROJECT_SOURCE_DIR} ${LIPCART_SYSTEM_PYTHON3})
set_tests_properties(Exports.C3dAndGltfMatchTheTrcAndCsvInIndependentReaders PROPERTIES TIMEOUT 120)

# Skips (77) without chromium or client/web/node_modules, except under CI=true, where it fails.
add_test(NAME Viewer.DrawsMarkersAndMovesTheMouthInHeadlessChromium
         COMMAND ${LIPCART_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.py
                 --lipcart $<TARGET_FILE:lipcart> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(Viewer.DrawsMarkersAndMovesTheMouthInHeadlessChromium PROPERTIES
                     TIMEOUT 120 SKIP_RETURN_CODE 77)
