# core: pure decomposition, relay, rewards, retrieval (Eigen only, no I/O).
add_subdirectory(core)
# io: file formats shared by the CLI and the daemon.
add_subdirectory(io)
# encode: image decoding, preprocessing and frozen visual encoders (OpenCV).
add_subdirectory(encode)
# report: figures for researchers.
add_subdirectory(report)
# bus: typed publish/subscribe over LCM.
add_subdirectory(bus)
# uvdd: the daemon.
add_subdirectory(uvdd)
