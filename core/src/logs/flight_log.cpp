#include "probecal/core/logs/flight_log.hpp"

namespace probecal::logs {

const LogColumn* LogMessage::Find(const std::string& column_name) const {
  for (const LogColumn& column : columns) {
    if (column.name == column_name) return &column;
  }
  return nullptr;
}

const LogMessage* FlightLog::Find(const std::string& name, int instance) const {
  const LogMessage* best = nullptr;
  for (const LogMessage& message : messages) {
    if (message.name != name) continue;
    if (instance >= 0) {
      if (message.instance == instance) return &message;
    } else if (best == nullptr || message.instance < best->instance) {
      best = &message;
    }
  }
  return best;
}

}  // namespace probecal::logs
