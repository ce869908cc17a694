#pragma once
// `mpseq serve`: start (bind, open the store, preload), serve, and drain on SIGTERM/SIGINT.
#include "server/config.hpp"

namespace mpseq::server {

// Runs the service until SIGTERM or SIGINT; the process exit status.
int serve(ServerConfig config);

}  // namespace mpseq::server
