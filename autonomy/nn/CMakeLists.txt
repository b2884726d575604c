# mite_nn: tensors, layers (forward, backward, counts), optimisers, safetensors I/O.
# Eigen for the products; nlohmann_json only to parse safetensors headers; the kernel (sim/) for
# bounded file reads and random streams, never the physics engine (checked at configure time).
find_package(Threads REQUIRED)
add_library(mite_nn
  tensor.cpp
  gemm.cpp
  conv.cpp
  pointwise.cpp
  depthwise.cpp
  activation.cpp
  batchnorm.cpp
  pool.cpp
  layers.cpp
  op_counts.cpp
  safetensors.cpp
  npy.cpp
  file_io.cpp
  loss.cpp
  optim.cpp
  quantize.cpp
  parallel.cpp
  memory.cpp
)
target_include_directories(mite_nn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mite_nn PUBLIC Eigen3::Eigen mite_kernel Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
