-- POST /v1/sequences with the grammar and the library inline (any replica can serve it): the body
-- is read from $WRK_BODY_FILE once; the seed rotates per request.
package.path = (os.getenv("WRK_SCRIPT_DIR") or ".") .. "/?.lua;" .. package.path
local report = require("report")

local file = assert(io.open(assert(os.getenv("WRK_BODY_FILE"), "WRK_BODY_FILE not set"), "rb"))
local template = file:read("*a")
file:close()
-- The body file carries "seed": 1; each request gets its own seed.
local prefix, suffix = string.match(template, '^(.*"seed"%s*:%s*)1(.*)$')
assert(prefix, 'the body file must contain "seed": 1')
local counter = 0

request = function()
  counter = counter + 1
  return wrk.format("POST", "/v1/sequences", {["Content-Type"] = "application/json"},
                    prefix .. tostring(counter) .. suffix)
end

done = report.done
