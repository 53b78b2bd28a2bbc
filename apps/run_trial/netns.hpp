#pragma once
/// \file
/// Private network namespace for a trial: every LCM process of the trial runs in it, so LCM's UDP
/// multicast never reaches the host network and parallel trials cannot hear each other.
#include <string>

namespace perceptive::app {

/// Moves the calling process into a new network namespace (unshare(CLONE_NEWNET); if that is not
/// permitted, a new user namespace with a new network namespace, mapping the caller to root in it), then
/// brings the loopback interface up with multicast enabled and adds the route 224.0.0.0/4 via lo.
/// Children forked afterwards inherit the namespace. Returns "" on success, else a message that says what
/// failed and why (e.g. "unshare(CLONE_NEWNET): Operation not permitted (not root ...)").
std::string enterPrivateNetworkNamespace();

/// What setNamespaceRmemMax did.
struct RmemMaxResult {
  long long before = -1;  ///< net.core.rmem_max read in the namespace before writing [bytes], -1 unreadable
  long long after = -1;   ///< read back after the attempt [bytes]
  bool written = false;   ///< the write succeeded
  std::string error;      ///< why the write failed ("" if it succeeded)
};

/// Writes `bytes` to /proc/sys/net/core/rmem_max of the current network namespace (call after
/// enterPrivateNetworkNamespace) and reads it back. Whether this setting is per network namespace
/// depends on the kernel: where it is global, a child namespace may not write it (EACCES / EPERM even as
/// root), and the result says so; the caller goes on (a socket's request above rmem_max is capped by the
/// kernel, or raised with SO_RCVBUFFORCE by a process with CAP_NET_ADMIN, as elevation_mapper does).
RmemMaxResult setNamespaceRmemMax(long long bytes);

}  // namespace perceptive::app
