# app: the Qt desktop application. hairstudio_core holds everything but main() so that the
# QTest suites drive the real classes.
add_library(hairstudio_core STATIC
  Autosave.cpp
  Autosave.h
  ComparisonPanel.cpp
  ComparisonPanel.h
  DistributionParamsForm.cpp
  DistributionParamsForm.h
  DocumentEditCommand.cpp
  DocumentEditCommand.h
  FigureLabels.cpp
  FigureLabels.h
  FillScalpDialog.cpp
  FillScalpDialog.h
  FitWispsDialog.cpp
  FitWispsDialog.h
  SavePath.cpp
  SavePath.h
  HairScene.cpp
  HairScene.h
  HairShadingDock.cpp
  HairShadingDock.h
  HairView.cpp
  HairView.h
  MainWindow.cpp
  MainWindow.h
  ReferenceAlignDialog.cpp
  ReferenceAlignDialog.h
  ReferenceHair.cpp
  ReferenceHair.h
  SeedEdit.cpp
  SeedEdit.h
  StatisticsChart.cpp
  StatisticsChart.h
  StatisticsDock.cpp
  StatisticsDock.h
  StatisticsModel.cpp
  StatisticsModel.h
  StrandCache.cpp
  StrandCache.h
  StyleSession.cpp
  StyleSession.h
  StyleSessionLoading.cpp
  StyleSessionUndo.cpp
  StyleSettingsDock.cpp
  StyleSettingsDock.h
  VerticalScrollArea.cpp
  VerticalScrollArea.h
  ViewRefresh.cpp
  ViewRefresh.h
  WispListDock.cpp
  WispListDock.h
  WispParamsDock.cpp
  WispParamsDock.h
)
set_target_properties(hairstudio_core PROPERTIES AUTOMOC ON)
target_include_directories(hairstudio_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(hairstudio_core PUBLIC widgets libhair Qt5::Widgets Qt5::Concurrent
                                             VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                             ${HAIR_VTK_CHART_MODULES}
                                      PRIVATE Threads::Threads libhair_build_info)
vtk_module_autoinit(TARGETS hairstudio_core MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                     ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(hairstudio_core)

add_executable(hairstudio main.cpp)
set_target_properties(hairstudio PROPERTIES AUTOMOC ON)
target_link_libraries(hairstudio PRIVATE hairstudio_core)
target_compile_definitions(hairstudio PRIVATE HAIR_VERSION="${PROJECT_VERSION}")
vtk_module_autoinit(TARGETS hairstudio MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                 ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(hairstudio)
install(TARGETS hairstudio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The desktop integration (freedesktop.org): the launcher entry, which opens style files; the
# icon; the style file's MIME type (desktop/hairstudio.xml). Desktops pick them up from
# <prefix>/share (the Debian package's triggers update their caches: cmake/Packaging.cmake).
install(FILES desktop/hairstudio.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES desktop/hairstudio.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES desktop/hairstudio.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages)
