# Layers, bottom up. Each is a library named after its folder; the app links them.
#   noise    - dependency-free Gabor noise (std C++ only)
#   config   - JSON descriptions (nlohmann-json) of noises, later scenes
#   imageio  - image files through OpenImageIO (atomic writes, FFT periodograms)
add_subdirectory(noise)
add_subdirectory(config)
add_subdirectory(imageio)
add_subdirectory(app)
add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(scene)
add_subdirectory(texture)
add_subdirectory(python)  # the Python module for studies (pybind11)
