# Drawing surface (Cairo), PNG and animated GIF (giflib) for scenario renderers. No LibTorch.
add_library(infobot_render STATIC canvas.cpp)
target_link_libraries(infobot_render PUBLIC infobot_scenarios PkgConfig::CAIRO GIF::GIF)
