-- GET /healthz: the server's floor (routing, logging, metrics, no handler work).
package.path = (os.getenv("WRK_SCRIPT_DIR") or ".") .. "/?.lua;" .. package.path
local report = require("report")
wrk.method = "GET"
wrk.path = "/healthz"
done = report.done
