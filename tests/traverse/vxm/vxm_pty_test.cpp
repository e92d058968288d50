// The driver scenarios of vxm_controller_test.cpp over a real pseudo-terminal: the simulated VXM
// served by ServeOnPty, the driver on OpenTransport("tty:/dev/pts/N"), a VirtualClock for both.
#include <gtest/gtest.h>

#include "probecal/traverse/simulated_device.hpp"
#include "vxm_link.hpp"

namespace probecal::traverse::vxm_test {
namespace {

Result<Link> MakePtyLink(std::shared_ptr<VxmDevice> device, std::shared_ptr<VirtualClock> clock) {
  auto server = ServeOnPty(device, clock);
  if (!server) return std::unexpected(server.error());
  std::shared_ptr<DeviceServer> shared(std::move(*server));
  auto transport = OpenTransport(shared->port());
  if (!transport) return std::unexpected(transport.error());
  Link link;
  link.port = shared->port();
  link.transport = std::move(*transport);
  link.with_device =
      [weak = std::weak_ptr<DeviceServer>(shared)](const std::function<void(VxmDevice&)>& f) {
        if (auto s = weak.lock())
          s->WithDevice([&](SimulatedDevice& d) { f(static_cast<VxmDevice&>(d)); });
      };
  link.keep_alive = shared;
  return link;
}

INSTANTIATE_TEST_SUITE_P(Pty, VxmDriverTest,
                         ::testing::Values(LinkParam{"pty", MakePtyLink, Milliseconds(200)}),
                         LinkName);

}  // namespace
}  // namespace probecal::traverse::vxm_test
