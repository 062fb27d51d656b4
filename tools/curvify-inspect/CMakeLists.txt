find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(curvify-inspect main.cpp)
target_link_libraries(curvify-inspect PRIVATE curvify_inspect curvify_io CLI11::CLI11 nlohmann_json::nlohmann_json curvify_warnings)
