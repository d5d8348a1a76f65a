# Pictures people can open: stick-figure GIF animations and PNG key-frame strips.
find_package(ZLIB REQUIRED)
mg_component(dataprep_render DEPS mg_core mg_dataprep_motion ZLIB::ZLIB)
