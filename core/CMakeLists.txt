skidvio_module(NAME core DEPS Eigen3::Eigen yaml-cpp ${OpenCV_LIBS})
