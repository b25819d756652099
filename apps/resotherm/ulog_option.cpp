#include "ulog_option.hpp"

namespace resotherm::app {

CLI::Option* add_topic_option(CLI::App& sub, std::string& topic) {
  return sub.add_option("--topic", topic,
                        "With a PX4 ULog as --input (FILE.ulg): the topic to read, NAME or NAME:INSTANCE (instance 0 "
                        "by default); its fields are the columns (pyulog's names: x, temperature, gyro_rad[0]) and "
                        "`timestamp` (µs) the time column (see `resotherm inspect FILE.ulg`)");
}

}  // namespace resotherm::app
