# The camera made real: MuJoCo's offscreen renderer on a headless GL context (EGL or OSMesa), the
# lens, the OpenCV detector, the rendered camera as a FrameSource, and its video.
visforce_layer(vision
  SOURCES gl_context.cpp scene_renderer.cpp lens.cpp target_detector.cpp rendered_camera.cpp camera_video.cpp
  PUBLIC visforce::core visforce::sim
  PRIVATE visforce::mujoco mujoco::mujoco visforce_deps::opencv_core visforce_deps::opencv_imgproc
          visforce_deps::opencv_calib3d visforce_deps::egl_headers visforce_deps::osmesa_headers ${CMAKE_DL_LIBS})
