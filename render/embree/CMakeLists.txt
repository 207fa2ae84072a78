# Embree stereo renderer (stereo_renderer.h)
