# curvify: the converter's command line (docs/cli.md). Links neither OpenImageIO nor GL.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_executable(curvify main.cpp plan.cpp batch.cpp report.cpp byte_size.cpp memory.cpp stop_signals.cpp)
target_link_libraries(curvify PRIVATE curvify_convert curvify_io curvify_inspect CLI11::CLI11
                      nlohmann_json::nlohmann_json curvify_warnings)
target_compile_definitions(curvify PRIVATE CURVIFY_VERSION="${PROJECT_VERSION}")
