-- GET /move_answer.json: a move's answer (54 KB), captured at start and served as a static file of
-- the web UI. No evaluation, no JSON: what this server, the kernel and wrk need to carry a move's
-- bytes alone, so the ceiling of POST /v1/tictactoe/move on this machine.
package.path = (os.getenv("WRK_SCRIPT_DIR") or ".") .. "/?.lua;" .. package.path
local report = require("report")
wrk.method = "GET"
wrk.path = "/move_answer.json"
done = report.done
