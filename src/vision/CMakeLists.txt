# The camera made real: MuJoCo's offscreen renderer on a headless GL context (EGL or OSMesa), the
# lens, the OpenCV detector, the rendered camera as a FrameSource, and its video.
# With VISFORCE_WITH_URDF also the three-dimensional scene's pictures (the spatial layer's scenarios).
set(vision_sources gl_context.cpp offscreen_scene.cpp scene_renderer.cpp lens.cpp target_detector.cpp rendered_camera.cpp ffmpeg.cpp
    camera_video.cpp)
set(vision_public visforce::core visforce::sim)
if(VISFORCE_WITH_URDF)
  list(APPEND vision_sources spatial_scene_renderer.cpp spatial_rendered_camera.cpp arm_video.cpp)
  list(APPEND vision_public visforce::robot visforce::spatial)
endif()
visforce_layer(vision
  SOURCES ${vision_sources}
  PUBLIC ${vision_public}
  PRIVATE visforce::mujoco mujoco::mujoco visforce_deps::opencv_core visforce_deps::opencv_imgproc
          visforce_deps::opencv_calib3d visforce_deps::egl_headers visforce_deps::osmesa_headers ${CMAKE_DL_LIBS})
