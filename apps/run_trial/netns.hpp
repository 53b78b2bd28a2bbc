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

}  // namespace perceptive::app
