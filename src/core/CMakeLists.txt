# The paper's model and control law: Eigen alone.
visforce_layer(core
  SOURCES arm.cpp camera.cpp wall.cpp target.cpp controller.cpp target_observer.cpp format.cpp l2_gain.cpp
  PUBLIC Eigen3::Eigen)
