// Talks to the antenna over a serial port: heartbeat, then a short probing plan. With no device
// given it starts the reference firmware simulator on a pseudo-terminal, so it runs anywhere.
//   feeler_serial_antenna                      simulator, obstacle at 0.4 m on the right
//   feeler_serial_antenna /dev/ttyACM0 [baud]  a real antenna
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include "firmware_simulator.hpp"
#include "serial_antenna.hpp"

int main(int argc, char** argv) {
  using namespace feeler::serial;
  std::unique_ptr<FirmwareSimulator> simulator;
  SerialAntenna::Settings settings;
  if (argc > 1) {
    settings.device_path = argv[1];
    if (argc > 2) settings.baud = std::atoi(argv[2]);
  } else {
    std::string why;
    if (!ptys_available(why)) {
      std::printf("skipped: no device given and no pseudo-terminal for the simulator (%s)\n", why.c_str());
      return kSkipExitCode;
    }
    PtyPair pty = open_pty_pair();
    simulator = std::make_unique<FirmwareSimulator>(
        pty.master_fd, FirmwareSimulator::Settings{.obstacle_at_m = [](const feeler::JointTarget& t) {
          return t.pan_rad > 0.1 ? std::optional(0.4) : std::nullopt;
        }});
    settings.device_path = pty.slave_path;
    std::printf("no device given: reference firmware simulator on %s\n", pty.slave_path.c_str());
  }

  try {
    SerialAntenna antenna(settings);
    const VersionResult version = antenna.query_version();
    if (!version.ok) {
      std::printf("heartbeat failed: %s\n", version.message.c_str());
      return 1;
    }
    std::printf("device: %s (protocol %d)\n", version.firmware.c_str(), version.protocol);
    const feeler::JointTarget plan[] = {{-0.3, -0.2, 0.6}, {0.0, -0.2, 0.6}, {0.3, -0.2, 0.6}};
    for (const auto& target : plan) {
      const feeler::MoveResult r = antenna.move_to(target);
      std::printf("move pan %+.2f rad tilt %+.2f rad extension %.2f m: %s", target.pan_rad, target.tilt_rad,
                  target.extension_m, feeler::to_string(r.status));
      if (r.status == feeler::MoveStatus::Blocked) {
        std::printf(" at %.3f m, %.0f%% along the move", r.blocked_at_extension_m, 100 * r.contact_fraction);
        if (const auto& j = r.contact_joints)
          std::printf(" (contact at pan %+.3f rad tilt %+.3f rad)", j->pan_rad, j->tilt_rad);
      }
      if (r.status == feeler::MoveStatus::Fault) std::printf(" (%s)", r.message.c_str());
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::printf("cannot use %s: %s\n", settings.device_path.c_str(), e.what());
    return 1;
  }
}
