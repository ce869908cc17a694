#include "engine/tasks/tictactoe/game.hpp"

#include <algorithm>

namespace mpseq::tasks::tictactoe {

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::ongoing:
      return "ongoing";
    case Outcome::person_won:
      return "person_won";
    case Outcome::robot_won:
      return "robot_won";
    case Outcome::draw:
      return "draw";
  }
  return "ongoing";
}

const std::array<std::array<int, 3>, 8>& lines() {
  static constexpr std::array<std::array<int, 3>, 8> kLines = {
      {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {0, 3, 6}, {1, 4, 7}, {2, 5, 8}, {0, 4, 8}, {2, 4, 6}}};
  return kLines;
}

Expected<Board> Board::parse(std::string_view text) {
  if (text.size() != 9)
    return Error::at("/board", "a board is 9 cells ('X', 'O' or '.') row-major, got " +
                                   std::to_string(text.size()) + " characters");
  Board board;
  std::vector<Problem> problems;
  for (int i = 0; i < 9; ++i) {
    const char c = text[i];
    if (c == 'X' || c == 'O' || c == '.') {
      board.cells_[i] = static_cast<Cell>(c);
    } else {
      const bool printable = c >= 0x20 && c < 0x7f;
      problems.push_back(
          Problem{"/board", "field " + std::to_string(i) + " is " +
                                (printable ? "'" + std::string(1, c) + "'" : "a control byte") +
                                "; use 'X' (person), 'O' (robot) or '.' (empty)"});
    }
  }
  if (!problems.empty()) {
    std::string message = problems.front().message;
    return Error::invalid("/board: " + message, std::move(problems));
  }
  return board;
}

Board Board::with(int field, Cell cell) const {
  Board b = *this;
  b.cells_[field] = cell;
  return b;
}

std::string Board::str() const {
  std::string s(9, '.');
  for (int i = 0; i < 9; ++i) s[i] = static_cast<char>(cells_[i]);
  return s;
}

int Board::count(Cell cell) const {
  return static_cast<int>(std::count(cells_.begin(), cells_.end(), cell));
}

std::vector<int> Board::empty_fields() const {
  std::vector<int> out;
  for (int i = 0; i < 9; ++i)
    if (cells_[i] == Cell::empty) out.push_back(i);
  return out;
}

static bool has_line(const Board& b, Cell who) {
  for (const auto& l : lines())
    if (b.at(l[0]) == who && b.at(l[1]) == who && b.at(l[2]) == who) return true;
  return false;
}

Outcome Board::outcome() const {
  if (has_line(*this, Cell::person)) return Outcome::person_won;
  if (has_line(*this, Cell::robot)) return Outcome::robot_won;
  return count(Cell::empty) == 0 ? Outcome::draw : Outcome::ongoing;
}

Expected<void> check_robot_turn(const Board& board) {
  const int xs = board.count(Cell::person), os = board.count(Cell::robot);
  const bool x_line = has_line(board, Cell::person), o_line = has_line(board, Cell::robot);
  if (xs != os + 1) {
    if (xs == os)
      return Error::at("/board",
                       "it is the person's turn: X moves first, so the robot moves when X has one "
                       "stone more than O (X " +
                           std::to_string(xs) + ", O " + std::to_string(os) + ")");
    return Error::at("/board", "impossible position: X has " + std::to_string(xs) + " stones and O " +
                                   std::to_string(os) + ", but X moves first and the players alternate");
  }
  if (x_line && o_line) return Error::at("/board", "impossible position: both players have three in a row");
  if (o_line)
    return Error::at("/board", "impossible position: O already has three in a row, yet X moved after that");
  if (x_line) return Error::at("/board", "the game is over: the person (X) has three in a row");
  if (board.count(Cell::empty) == 0) return Error::at("/board", "the game is over: the board is full (draw)");
  return {};
}

namespace {

constexpr int kBoards = 19683;  // 3^9

// Backward induction over the game tree with a memo of all 3^9 boards. Scores are from the mover's
// view: a win in fewer plies scores higher (10 - plies), a loss later scores higher, a draw is 0.
class Solver {
 public:
  int score(const Board& b, Cell mover) {
    const int key = index(b);
    if (known_[key]) return memo_[key];
    int result;
    const Cell other = mover == Cell::person ? Cell::robot : Cell::person;
    if (has_line(b, other)) {
      result = -(10 - (9 - b.count(Cell::empty)));  // the previous move won: a loss, sooner is worse
    } else if (b.count(Cell::empty) == 0) {
      result = 0;
    } else {
      result = -1000;
      for (int f = 0; f < 9; ++f)
        if (b.at(f) == Cell::empty) result = std::max(result, -score(b.with(f, mover), other));
    }
    known_[key] = true;
    memo_[key] = static_cast<signed char>(result);
    return result;
  }

  static int index(const Board& b) {
    int k = 0;
    for (int i = 0; i < 9; ++i) k = k * 3 + (b.at(i) == Cell::empty ? 0 : b.at(i) == Cell::person ? 1 : 2);
    return k;
  }

  std::vector<signed char> take_memo() { return std::move(memo_); }

 private:
  // On the heap: handlers run on server threads whose stacks we do not choose.
  std::vector<signed char> memo_ = std::vector<signed char>(kBoards, 0);
  std::vector<bool> known_ = std::vector<bool>(kBoards, false);
};

Cell mover_of(const Board& b) {
  return b.count(Cell::person) == b.count(Cell::robot) ? Cell::person : Cell::robot;
}

Board board_at(int index) {
  Board b;
  for (int i = 8; i >= 0; --i, index /= 3)
    if (index % 3 != 0) b = b.with(i, index % 3 == 1 ? Cell::person : Cell::robot);
  return b;
}

// The score of every board with a legal stone count, solved once per process (a request solving
// its own subtree spends 17 % of a move's server time on it). Scores fit in a signed char (|s| <= 10).
const std::vector<signed char>& score_table() {
  static const std::vector<signed char> table = [] {
    Solver solver;
    for (int k = 0; k < kBoards; ++k) {
      const Board b = board_at(k);
      const int xs = b.count(Cell::person), os = b.count(Cell::robot);
      if (xs == os || xs == os + 1) solver.score(b, mover_of(b));
    }
    return solver.take_memo();
  }();
  return table;
}

int score(const Board& b) { return score_table()[Solver::index(b)]; }

}  // namespace

int value_for_mover(const Board& board) {
  const int s = score(board);
  return s > 0 ? 1 : s < 0 ? -1 : 0;
}

std::vector<int> best_robot_fields(const Board& board) {
  int best = -1000;
  std::vector<int> fields;
  for (int f : board.empty_fields()) {
    const int s = -score(board.with(f, Cell::robot));
    if (s > best) {
      best = s;
      fields.clear();
    }
    if (s == best) fields.push_back(f);
  }
  return fields;
}

Expected<RobotMove> choose_robot_move(const Board& board, std::span<const std::string> remaining_stones,
                                      std::uint64_t seed) {
  if (auto ok = check_robot_turn(board); !ok) return ok.error();
  if (remaining_stones.empty()) return Error::at("/stones", "the robot has no stone left to place");
  Random random(seed);
  RobotMove move;
  move.stone = remaining_stones[random.below(remaining_stones.size())];
  const std::vector<int> best = best_robot_fields(board);
  move.field = best[random.below(best.size())];
  move.after = board.with(move.field, Cell::robot);
  return move;
}

}  // namespace mpseq::tasks::tictactoe
