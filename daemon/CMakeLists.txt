# core: pure decomposition, relay, rewards, retrieval (Eigen only, no I/O).
add_subdirectory(core)
# io: file formats shared by the CLI and the daemon.
add_subdirectory(io)
# options: option tables (flags, --config, --print-config) and the last-resort handler.
add_subdirectory(options)
# encode: image decoding, preprocessing and frozen visual encoders (OpenCV).
add_subdirectory(encode)
# report: figures for researchers.
add_subdirectory(report)
# bus: typed publish/subscribe over LCM.
add_subdirectory(bus)
# uvdd: the daemon.
add_subdirectory(uvdd)
