# arreg_sim: host-only scene renderer (double precision, heap allowed, deterministic).
# The top level provides Eigen3::Eigen and PNG::PNG; the guarded find_package calls only make this folder
# buildable on its own. Never linked by anything under firmware/.
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()
if(NOT TARGET PNG::PNG)
  find_package(PNG REQUIRED)
endif()

add_library(arreg_sim STATIC
  src/camera_model.cpp
  src/pose.cpp
  src/target_model.cpp
  src/rng.cpp
  src/scene.cpp
  src/clutter.cpp
  src/clutter_gen.cpp
  src/render.cpp
  src/photometry.cpp
  src/truth.cpp
  src/image_io.cpp
  src/xbus_encoder.cpp
  src/imu_model.cpp
  src/imu_session.cpp
  src/json.cpp
  src/trajectory.cpp
  src/scenario.cpp
  src/session_model.cpp
  src/imu_stream.cpp
  src/render_pool.cpp
)
target_include_directories(arreg_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(arreg_sim PUBLIC cxx_std_20)
find_package(Threads REQUIRED)
target_link_libraries(arreg_sim PUBLIC Eigen3::Eigen Threads::Threads PRIVATE PNG::PNG)

if(TARGET arreg_warnings)
  target_link_libraries(arreg_sim PRIVATE arreg_warnings)
else()
  target_compile_options(arreg_sim PRIVATE -Wall -Wextra -Werror)
endif()
