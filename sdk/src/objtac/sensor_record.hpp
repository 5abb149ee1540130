#pragma once
// Internal to the ObjTac writer (io.cpp): a trial's sensor record and the check of its forces
// against the sensor's pad (sensor.cpp).
#include <cstdint>
#include <string>

namespace vtla::objtac {

// Error at `where` unless `sensor` is known and its pad has `n_taxels` taxels.
void check_trial_sensor(const std::string& sensor, int64_t n_taxels, const std::string& where);
// Writes <dir>/sensor.yaml (name, layout, pad) for a known sensor; `dir` is the trial's temp folder.
void write_sensor_record(const std::string& dir, const std::string& sensor);

}  // namespace vtla::objtac
