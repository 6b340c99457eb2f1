#pragma once
// Puts a token-bucket qdisc (tbf) at the root of a network interface over rtnetlink, as
// `tc qdisc replace dev IF root tbf rate R burst B limit L` would, without needing iproute2
// in the guest (the arm64 guest cannot run the host's x86-64 tc).
#include <cstdint>

namespace terrastat::test::vm {

// 0 on success, else the negative errno the kernel (or the socket) reported.
int replace_root_tbf(const char* ifname, std::uint32_t rate_bytes_per_s, std::uint32_t burst_bytes,
                     std::uint32_t limit_bytes);

}  // namespace terrastat::test::vm
