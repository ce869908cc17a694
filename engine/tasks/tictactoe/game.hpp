#pragma once
// The game side of the paper's experiment: the board, whose turn it is, and the robot's choice of
// stone (at random among those left) and field (stochastic backward induction: optimal play, ties
// broken at random). X is the person and moves first; O is the robot.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/core/random.hpp"

namespace mpseq::tasks::tictactoe {

enum class Cell : char { empty = '.', person = 'X', robot = 'O' };

enum class Outcome { ongoing, person_won, robot_won, draw };
const char* to_string(Outcome outcome);

class Board {
 public:
  Board() { cells_.fill(Cell::empty); }
  // "X.O......": nine cells row-major, 'X', 'O' or '.'. Errors name the offending position.
  static Expected<Board> parse(std::string_view text);

  Cell at(int field) const { return cells_[field]; }
  Board with(int field, Cell cell) const;
  std::string str() const;
  int count(Cell cell) const;
  std::vector<int> empty_fields() const;
  Outcome outcome() const;
  bool operator==(const Board&) const = default;

 private:
  std::array<Cell, 9> cells_{};
};

// The eight lines of three.
const std::array<std::array<int, 3>, 8>& lines();

// Checks that the robot may move on `board`: the person has made exactly one move more, the game is
// not over and the position could arise in play. The error says why not.
Expected<void> check_robot_turn(const Board& board);

// The game-theoretic value of `board` for the player to move (X moves when the counts are equal),
// as +1/0/-1 for win/draw/loss with perfect play. Defined for legal stone counts (X equal to O or
// one more); any other board scores 0 (the table of all boards is solved once per process).
int value_for_mover(const Board& board);

// Every field that keeps the robot's best achievable result; among wins the fastest, among losses
// the slowest. Requires check_robot_turn(board).
std::vector<int> best_robot_fields(const Board& board);

// The paper's choice: a remaining stone uniformly at random, then a best field uniformly at random,
// both from one seeded stream (stone first).
struct RobotMove {
  int field = -1;
  std::string stone;
  Board after;
};
Expected<RobotMove> choose_robot_move(const Board& board, std::span<const std::string> remaining_stones,
                                      std::uint64_t seed);

}  // namespace mpseq::tasks::tictactoe
