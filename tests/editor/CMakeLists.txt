# Editor tests: the real `cagedeform` binary under Xvfb, driven with xdotool
# as a person would (mouse moves, clicks, drags, key presses). The test program
# starts the editor, watches its --state-file snapshots and its output files.

# The editor's model without GL (history, document, when to deform, which control buffers to send,
# the scene loader, the scene resolution, the pose edit, the triangles' draw order, the bind service,
# the gizmo's pivot and axes):
# plain unit tests; no GL is linked.
add_executable(editor_model_tests history_tests.cpp document_tests.cpp deform_step_tests.cpp
  control_uploads_tests.cpp scene_resolution_tests.cpp scene_load_tests.cpp pose_edit_tests.cpp task_tests.cpp
  draw_order_tests.cpp bind_service_tests.cpp pivot_tests.cpp ${CMAKE_SOURCE_DIR}/src/editor/draw_order.cpp
  ${CMAKE_SOURCE_DIR}/src/editor/pivot.cpp
  ${CMAKE_SOURCE_DIR}/src/editor/history.cpp ${CMAKE_SOURCE_DIR}/src/editor/document.cpp
  ${CMAKE_SOURCE_DIR}/src/editor/deform_step.cpp ${CMAKE_SOURCE_DIR}/src/editor/bind_service.cpp
  ${CMAKE_SOURCE_DIR}/src/editor/scene_load.cpp ${CMAKE_SOURCE_DIR}/src/editor/pose_edit.cpp)
target_include_directories(editor_model_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(editor_model_tests PRIVATE cagedeform_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(editor_model_tests TEST_PREFIX editor. DISCOVERY_TIMEOUT 60)

# The vector-field mode's level-set worker (OpenVDB when the build has it).
add_executable(editor_levelset_tests level_set_worker_tests.cpp ${CMAKE_SOURCE_DIR}/src/editor/level_set_worker.cpp)
target_include_directories(editor_levelset_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(editor_levelset_tests PRIVATE cagedeform_core GTest::gtest GTest::gtest_main)
target_compile_definitions(editor_levelset_tests PRIVATE CAGEDEFORM_TEST_DATA="${CMAKE_BINARY_DIR}/test-data")
if(CAGEDEFORM_HAVE_LEVELSET)
  target_link_libraries(editor_levelset_tests PRIVATE cagedeform_levelset)
endif()
gtest_discover_tests(editor_levelset_tests TEST_PREFIX editor. DISCOVERY_TIMEOUT 60)

# The popups as free functions, and the frames' fingerprint, drawn by a Dear ImGui context with no window and no GL.
add_executable(editor_panel_tests panel_tests.cpp frame_look_tests.cpp ${CMAKE_SOURCE_DIR}/src/editor/frame_look.cpp
  ${CMAKE_SOURCE_DIR}/src/editor/popups.cpp
  ${CMAKE_SOURCE_DIR}/src/editor/panels.cpp ${CMAKE_SOURCE_DIR}/src/editor/document.cpp
  ${CMAKE_SOURCE_DIR}/src/editor/history.cpp ${CMAKE_SOURCE_DIR}/src/editor/selection_panel.cpp
  ${CMAKE_SOURCE_DIR}/src/editor/levels_panel.cpp ${CMAKE_SOURCE_DIR}/src/editor/vf_panel.cpp)
target_include_directories(editor_panel_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(editor_panel_tests PRIVATE cagedeform_core PkgConfig::IMGUI GTest::gtest GTest::gtest_main)
gtest_discover_tests(editor_panel_tests TEST_PREFIX editor. DISCOVERY_TIMEOUT 60)
find_program(XVFB_RUN xvfb-run)
find_program(XDOTOOL xdotool)
if(NOT XVFB_RUN OR NOT XDOTOOL)
  message(STATUS "editor tests skipped: xvfb-run or xdotool not found")
  return()
endif()

add_executable(editor_tests editor_tests.cpp project_tests.cpp fixes_tests.cpp quad_tests.cpp levels_tests.cpp
  locals_tests.cpp outside_tests.cpp gizmo_tests.cpp origin_tests.cpp views_tests.cpp)
target_include_directories(editor_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
find_package(X11 REQUIRED)  # the harness reads the screen back from Xvfb
target_link_libraries(editor_tests PRIVATE cagedeform_core GTest::gtest GTest::gtest_main
  nlohmann_json::nlohmann_json PkgConfig::STB X11::X11)
target_compile_definitions(editor_tests PRIVATE
  CAGEDEFORM_BIN="$<TARGET_FILE:cagedeform>"
  CAGEDEFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  XDOTOOL="${XDOTOOL}")
add_dependencies(editor_tests cagedeform)

# One X server per test (xvfb-run -a picks a free display).
foreach(name Screenshot EndToEnd Responsiveness BadFile EscapeClosesTheMenu)
  add_test(NAME editor.${name}
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
            $<TARGET_FILE:editor_tests> --gtest_filter=Editor.${name})
  set_tests_properties(editor.${name} PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endforeach()
foreach(name SaveReplayOpen Recovery BadSession SoftSelection Keyframes AutoCage QuitKeepsWork AskBeforeReplacing
             VectorFieldStrokesInSession VectorFieldLevelSet)
  add_test(NAME editor.project.${name}
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
            $<TARGET_FILE:editor_tests> --gtest_filter=Project.${name})
  set_tests_properties(editor.project.${name} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()
foreach(name DrawnWithoutDiagonals ExportPosedCageKeepsTheFaces QgcBindsTheCageAsDrawn)
  add_test(NAME editor.quads.${name}
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
            $<TARGET_FILE:editor_tests> --gtest_filter=Quads.${name})
  set_tests_properties(editor.quads.${name} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()
foreach(name IdleSleeps VectorFieldOnFfdPose HarmonicGridRebinds NewCageDropsOldEdits SessionInRecentFiles
             NoCageDialogChangesNothing NumpadViews ModalTransformsTyped
             RebindReusesTheReplacedBindingsStorage AFinishedBindWakesTheSleepingLoop ShortcutsStayUnderTheFileBrowser
             ABindUnderLoadGetsItsShare FramesThatChangeNothingAreNotDrawn
             AQuickRebindFlashesNoProgressBar)
  add_test(NAME editor.fixes.${name}
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
            $<TARGET_FILE:editor_tests> --gtest_filter=Fixes.${name})
  set_tests_properties(editor.fixes.${name} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()
add_test(NAME editor.levels.DragBothLevelsUndoTwiceSaveReplay
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
          $<TARGET_FILE:editor_tests> --gtest_filter=Levels.DragBothLevelsUndoTwiceSaveReplay)
set_tests_properties(editor.levels.DragBothLevelsUndoTwiceSaveReplay PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
add_test(NAME editor.levels.EditRestShapeRebindsLiveAndUndoes
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
          $<TARGET_FILE:editor_tests> --gtest_filter=Levels.EditRestShapeRebindsLiveAndUndoes)
set_tests_properties(editor.levels.EditRestShapeRebindsLiveAndUndoes PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
foreach(name DrawnDraggedUndoneSavedReplayed AddedFromPanelDraggedReplayed UnderCoarseCageReplayed
             StrokesOnTopOfTheStackReplayed)
  add_test(NAME editor.locals.${name}
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
            $<TARGET_FILE:editor_tests> --gtest_filter=Locals.${name})
  set_tests_properties(editor.locals.${name} PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
endforeach()
add_test(NAME editor.outside.VerticesThroughTheCageDrawnAndCounted
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
          $<TARGET_FILE:editor_tests> --gtest_filter=Outside.VerticesThroughTheCageDrawnAndCounted)
set_tests_properties(editor.outside.VerticesThroughTheCageDrawnAndCounted PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
foreach(name LocalAxesFollowTheNormalPlanesOffTheArrows PivotBoundingBoxCentreAndCursor AxisLocksFollowTheLocalAxes)
  add_test(NAME editor.gizmo.${name}
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
            $<TARGET_FILE:editor_tests> --gtest_filter=Gizmo.${name})
  set_tests_properties(editor.gizmo.${name} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()
add_test(NAME editor.origin.FarSceneDrawnPickedDraggedExportedAsAtTheOrigin
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
          $<TARGET_FILE:editor_tests> --gtest_filter=Origin.FarSceneDrawnPickedDraggedExportedAsAtTheOrigin)
set_tests_properties(editor.origin.FarSceneDrawnPickedDraggedExportedAsAtTheOrigin PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
add_test(NAME editor.views.WeightViewFollowsTheSelectionRevisionFollowsTheEdits
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
          $<TARGET_FILE:editor_tests> --gtest_filter=Views.WeightViewFollowsTheSelectionRevisionFollowsTheEdits)
set_tests_properties(editor.views.WeightViewFollowsTheSelectionRevisionFollowsTheEdits PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
