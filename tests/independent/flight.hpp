// SPDX-License-Identifier: GPL-3.0-or-later
// One generated flight: options, plan, truth history, clocks and biases, and the writers of its
// files (each in its own source file).
#pragma once

#include <string>

#include "aircraft.hpp"
#include "probe.hpp"
#include "scenario.hpp"

namespace indep {

// Each sensor's clock reading at the start of the record (true time 0); readings advance at
// (1 + drift) seconds per second.
struct Clocks {
  double autopilot = 0.0;  // seconds since boot
  double ins = 0.0;        // VN-300 TimeStartup
  double daq = 0.0;        // DAQ time_s
  double daq_drift_ppm = 0.0;
};

struct Flight {
  Options opt;
  Scenario sc;
  Biases bias;
  Clocks clk;
  ProbeModel probe;
  History hist;
  double StartUnix() const { return static_cast<double>(sc.start_unix_ns) * 1e-9; }
  double Duration() const { return sc.duration; }
};

std::string WriteAutopilotLog(const Flight& f);                    // autopilot.bin
void WriteInsAndTruth(const Flight& f, std::string* ins, std::string* truth);  // ins.vn300, truth.csv
std::string WriteProbeDaq(const Flight& f);                        // probe_daq.csv
std::string WriteImet(const Flight& f);                            // imet.txt
std::string WriteFlightJson(const Flight& f);                      // flight.json

}  // namespace indep
