skidvio_module(NAME filter DEPS skidvio::core)
