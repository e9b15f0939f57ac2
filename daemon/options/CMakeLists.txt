# uvd_options: what every program's main() shares. The option-table machinery (typed options
# driving CLI11 flags, --help, validation, the TOML --config file, --print-config and
# --help-markdown, the generated option reference of docs/options.md; each
# program keeps its own Config struct and table), the decomposition options with the core's
# defaults and bounds, the last-resort handler and the SIGINT/SIGTERM stop flag. No LCM.
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
add_library(uvd_options config_file.cpp help_markdown.cpp last_resort.cpp stop_signal.cpp toml.cpp)
uvd_layer_headers(uvd_options PUBLIC daemon/options)
target_link_libraries(uvd_options PUBLIC uvd_core CLI11::CLI11 fmt::fmt
                      PRIVATE tomlplusplus::tomlplusplus)
