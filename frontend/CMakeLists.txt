skidvio_module(NAME frontend DEPS skidvio::core ${OpenCV_LIBS})
