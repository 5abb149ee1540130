# Tactile pipeline: sensor model and quantisation, tactile images (normalisation, stitching,
# resize), layouts and the forces CSV, pad pressure statistics. OpenCV is linked to compare resize() with cv::resize.
vtla_add_test(test_tactile SOURCES test_sensor_model.cpp test_tactile_image.cpp test_layout_csv.cpp test_contact_stats.cpp
  LINK vtla::vtla ${OpenCV_LIBS})
target_include_directories(test_tactile PRIVATE ${OpenCV_INCLUDE_DIRS})
