-- POST /v1/tictactoe/move: the robot's reply to a board, a whole evaluation per request. Boards and
-- seeds rotate so that no cache can answer; every board is one the robot (O) can move on.
package.path = (os.getenv("WRK_SCRIPT_DIR") or ".") .. "/?.lua;" .. package.path
local report = require("report")

local boards = {}
for board in string.gmatch(os.getenv("WRK_BOARDS") or "X........", "[^,]+") do
  boards[#boards + 1] = board
end
local counter = 0

request = function()
  counter = counter + 1
  local body = string.format('{"board": "%s", "seed": %d}', boards[(counter % #boards) + 1], counter)
  return wrk.format("POST", "/v1/tictactoe/move", {["Content-Type"] = "application/json"}, body)
end

done = report.done
