# Benchmark of the identification: a 60 s, 100 Hz log, four channels, paper structure.
find_package(benchmark REQUIRED)
add_executable(bench_identification bench_identification.cpp)
target_link_libraries(bench_identification PRIVATE wayguide_estimators benchmark::benchmark)

# The 6-DOF identification experiment whose figures docs/identification.md quotes.
add_executable(identification_experiment identification_experiment.cpp)
target_link_libraries(identification_experiment PRIVATE wayguide_estimators wayguide_app)
