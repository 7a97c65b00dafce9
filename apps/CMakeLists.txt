add_executable(stepaside stepaside/main.cpp)
target_link_libraries(stepaside PRIVATE stepaside_eval CLI11::CLI11 spdlog::spdlog stepaside_warnings)
