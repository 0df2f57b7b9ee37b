# Third-party dependencies, all from Debian 12 packages (scripts/install-deps.sh installs them).
# Eigen is the only public dependency; everything else stays inside src/.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl 0.6 REQUIRED)
find_package(assimp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)  # PNG through libpng, not imgcodecs
find_package(CGAL REQUIRED)
find_package(Qhull REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)  # the PNG codec (src/scene/png_codec.cpp)
