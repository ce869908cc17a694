-- POST /v1/tictactoe/move: the robot's reply to a board, a whole evaluation per request. Boards and
-- seeds rotate so that no cache can answer; every board is one the robot (O) can move on.
package.path = (os.getenv("WRK_SCRIPT_DIR") or ".") .. "/?.lua;" .. package.path
local report = require("report")

local boards = {}
for board in string.gmatch(os.getenv("WRK_BOARDS") or "X........", "[^,]+") do
  boards[#boards + 1] = board
end
-- WRK_MOVE_OPTIONS: the request's "options" (a JSON object, e.g. {"trajectory_samples": 10}); none by default.
local options = os.getenv("WRK_MOVE_OPTIONS") or ""
local counter = 0

request = function()
  counter = counter + 1
  local body
  if options ~= "" then
    body = string.format('{"board": "%s", "seed": %d, "options": %s}', boards[(counter % #boards) + 1], counter, options)
  else
    body = string.format('{"board": "%s", "seed": %d}', boards[(counter % #boards) + 1], counter)
  end
  return wrk.format("POST", "/v1/tictactoe/move", {["Content-Type"] = "application/json"}, body)
end

done = report.done
