# Finds the third-party libraries. The order matters on Debian 12 (see docs/platform-notes.md):
# Qt6 before PCL, VTK after PCL, and PCL's imported targets scrubbed of VTK::GUISupportQt, which
# would otherwise drag Qt5 into the link (Qt5 and Qt6 cannot share a process).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d rgbd surface_matching videoio)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)  # crc32 of the forest files

if(LCHF_BUILD_GUI)
  set(QT_NO_CREATE_VERSIONLESS_TARGETS ON)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Charts Test)
endif()

find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search registration)
foreach(component IN LISTS PCL_TO_FIND_COMPONENTS)
  set(pcl_target pcl_${component})
  if(TARGET ${pcl_target})
    get_target_property(links ${pcl_target} INTERFACE_LINK_LIBRARIES)
    if(links)
      list(REMOVE_ITEM links VTK::GUISupportQt)
      set_target_properties(${pcl_target} PROPERTIES INTERFACE_LINK_LIBRARIES "${links}")
    endif()
  endif()
endforeach()

if(LCHF_BUILD_GUI)
  # Explicit VTK modules only; never GUISupportQt (Qt5).
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonTransforms FiltersSources FiltersCore
    RenderingCore RenderingOpenGL2 RenderingAnnotation InteractionStyle InteractionWidgets)
endif()
