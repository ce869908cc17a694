# Project tools: small programs that produce files the repository ships.
add_subdirectory(tictactoe_demos)
add_subdirectory(induction_compare)
