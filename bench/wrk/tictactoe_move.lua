-- POST /v1/tictactoe/move: the robot's reply to a board, a whole evaluation per request. Boards and
-- seeds rotate so that no cache can answer; every board is one the robot (O) can move on.
package.path = (os.getenv("WRK_SCRIPT_DIR") or ".") .. "/?.lua;" .. package.path
local report = require("report")

local boards = {}
for board in string.gmatch(os.getenv("WRK_BOARDS") or "X........", "[^,]+") do
  boards[#boards + 1] = board
end
-- WRK_MOVE_OPTIONS: the request's "options" (a JSON object, e.g. {"trajectory_samples": 10}); none by default.
-- WRK_MOVE_INCLUDE: the request's "include" (a JSON array, e.g. ["terminals", "weights"]); none by default.
local options = os.getenv("WRK_MOVE_OPTIONS") or ""
local include = os.getenv("WRK_MOVE_INCLUDE") or ""
local extra = ""
if options ~= "" then extra = extra .. ', "options": ' .. options end
if include ~= "" then extra = extra .. ', "include": ' .. include end
local counter = 0

request = function()
  counter = counter + 1
  local body = string.format('{"board": "%s", "seed": %d%s}', boards[(counter % #boards) + 1], counter, extra)
  return wrk.format("POST", "/v1/tictactoe/move", {["Content-Type"] = "application/json"}, body)
end

done = report.done
