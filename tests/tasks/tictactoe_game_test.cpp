// The robot's game play against an independent exhaustive minimax, on every board that can arise.
#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/tasks/tictactoe/game.hpp"

namespace mpseq::tasks::tictactoe {
namespace {

// --- An independent reference on plain strings: no memo, no shared helpers with game.cpp. ---
bool wins(const std::string& b, char who) {
  const int l[8][3] = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {0, 3, 6},
                       {1, 4, 7}, {2, 5, 8}, {0, 4, 8}, {2, 4, 6}};
  for (auto& line : l)
    if (b[line[0]] == who && b[line[1]] == who && b[line[2]] == who) return true;
  return false;
}

// Minimax from O's point of view: O maximises, X minimises. A win at total ply count t scores
// 10 - t for O (so sooner is better), a loss -(10 - t), a draw 0.
int reference_score(std::string b, bool o_to_move) {
  const int plies = static_cast<int>(std::count_if(b.begin(), b.end(), [](char c) { return c != '.'; }));
  if (wins(b, 'O')) return 10 - plies;
  if (wins(b, 'X')) return -(10 - plies);
  if (plies == 9) return 0;
  int best = o_to_move ? -100 : 100;
  for (int i = 0; i < 9; ++i) {
    if (b[i] != '.') continue;
    b[i] = o_to_move ? 'O' : 'X';
    const int s = reference_score(b, !o_to_move);
    b[i] = '.';
    best = o_to_move ? std::max(best, s) : std::min(best, s);
  }
  return best;
}

std::set<int> reference_best(const std::string& b) {
  std::map<int, std::set<int>> by_score;
  for (int i = 0; i < 9; ++i) {
    if (b[i] != '.') continue;
    std::string c = b;
    c[i] = 'O';
    by_score[reference_score(c, false)].insert(i);
  }
  return by_score.rbegin()->second;
}

// Every board reachable in play on which it is O's turn and the game goes on.
std::vector<std::string> robot_turn_boards() {
  std::set<std::string> seen;
  std::vector<std::string> out;
  std::function<void(std::string, bool)> walk = [&](std::string b, bool o_to_move) {
    if (!seen.insert(b + (o_to_move ? "o" : "x")).second) return;
    if (wins(b, 'X') || wins(b, 'O') || b.find('.') == std::string::npos) return;
    if (o_to_move) out.push_back(b);
    for (int i = 0; i < 9; ++i) {
      if (b[i] != '.') continue;
      b[i] = o_to_move ? 'O' : 'X';
      walk(b, !o_to_move);
      b[i] = '.';
    }
  };
  walk(".........", false);
  return out;
}

TEST(TicTacToeGame, BestFieldsEqualExhaustiveMinimaxOnEveryReachableBoard) {
  const auto boards = robot_turn_boards();
  ASSERT_EQ(boards.size(), 2097u);  // known count: non-terminal positions with O to move
  for (const auto& text : boards) {
    auto board = Board::parse(text);
    ASSERT_TRUE(board) << text;
    ASSERT_TRUE(check_robot_turn(*board)) << text;
    const auto best = best_robot_fields(*board);
    EXPECT_EQ(std::set<int>(best.begin(), best.end()), reference_best(text)) << text;
  }
}

TEST(TicTacToeGame, ValueForMoverMatchesReferenceSign) {
  for (const auto& text : robot_turn_boards()) {
    const int s = reference_score(text, true);
    EXPECT_EQ(value_for_mover(*Board::parse(text)), s > 0 ? 1 : s < 0 ? -1 : 0) << text;
  }
  EXPECT_EQ(value_for_mover(Board()), 0);  // tic-tac-toe is a draw with perfect play
}

TEST(TicTacToeGame, RobotNeverLosesAgainstAnyPersonStrategy) {
  // Every sequence of person moves, against the robot with several seeds.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    int games = 0;
    std::function<void(Board, std::uint64_t)> play = [&](Board b, std::uint64_t s) {
      for (int f : b.empty_fields()) {
        Board after_x = b.with(f, Cell::person);
        if (after_x.outcome() != Outcome::ongoing) {
          ASSERT_NE(after_x.outcome(), Outcome::person_won) << after_x.str();
          ++games;
          continue;
        }
        const std::vector<std::string> stones = {"0", "1", "2", "3", "4"};
        auto move = choose_robot_move(after_x, stones, s * 1000 + f);
        ASSERT_TRUE(move) << after_x.str();
        if (move->after.outcome() != Outcome::ongoing) {
          ++games;
          continue;
        }
        play(move->after, s + 1);
      }
    };
    play(Board(), seed);
    EXPECT_GT(games, 100);
  }
}

TEST(TicTacToeGame, TakesAnImmediateWinAndBlocks) {
  // Row 1 holds O at 3 and 4: field 5 wins at once; X threatens 2 in the next position.
  auto win = choose_robot_move(*Board::parse("XX.OO.X.."), std::vector<std::string>{"0"}, 9);
  ASSERT_TRUE(win);
  EXPECT_EQ(win->field, 5);
  EXPECT_EQ(win->after.outcome(), Outcome::robot_won);
  auto block = best_robot_fields(*Board::parse("XX..O...."));
  EXPECT_EQ(block, std::vector<int>{2});
}

TEST(TicTacToeGame, TiesAndStonesAreDrawnUniformlyAndReproducibly) {
  const Board board = *Board::parse("....X....");  // best replies: the four corners
  const auto best = best_robot_fields(board);
  ASSERT_EQ(std::set<int>(best.begin(), best.end()), (std::set<int>{0, 2, 6, 8}));
  const std::vector<std::string> stones = {"0", "1", "2", "3", "4"};
  std::map<int, int> fields;
  std::map<std::string, int> picked;
  const int n = 4000;
  for (int seed = 0; seed < n; ++seed) {
    auto m = choose_robot_move(board, stones, seed);
    ASSERT_TRUE(m);
    ++fields[m->field];
    ++picked[m->stone];
    auto again = choose_robot_move(board, stones, seed);
    EXPECT_EQ(again->field, m->field);
    EXPECT_EQ(again->stone, m->stone);
  }
  // Chi-square against uniform; 3 and 4 degrees of freedom, critical values at p = 0.001.
  auto chi2 = [](const auto& counts, double expected) {
    double c = 0;
    for (const auto& [k, v] : counts) c += (v - expected) * (v - expected) / expected;
    return c;
  };
  EXPECT_EQ(fields.size(), 4u);
  EXPECT_LT(chi2(fields, n / 4.0), 16.27);
  EXPECT_EQ(picked.size(), 5u);
  EXPECT_LT(chi2(picked, n / 5.0), 18.47);
}

TEST(TicTacToeGame, MalformedBoardsAreRejectedWithTheReason) {
  auto short_board = Board::parse("X.O");
  ASSERT_FALSE(short_board);
  EXPECT_NE(short_board.error().message.find("9 cells"), std::string::npos);
  auto bad_char = Board::parse("X.Oa.....");
  ASSERT_FALSE(bad_char);
  EXPECT_NE(bad_char.error().message.find("field 3"), std::string::npos);
  EXPECT_EQ(bad_char.error().problems.at(0).where, "/board");
  auto control = Board::parse(std::string("X.O\n.....", 9));
  ASSERT_FALSE(control);
  EXPECT_NE(control.error().message.find("control byte"), std::string::npos);
}

TEST(TicTacToeGame, FinishedAndImpossibleBoardsSayWhy) {
  auto reason = [](const char* text) {
    auto ok = check_robot_turn(*Board::parse(text));
    return ok ? std::string("ok") : ok.error().message;
  };
  EXPECT_EQ(reason("X........"), "ok");
  EXPECT_NE(reason(".........").find("person's turn"), std::string::npos);
  EXPECT_NE(reason("XO.......").find("person's turn"), std::string::npos);
  EXPECT_NE(reason("XXX......").find("impossible"), std::string::npos);
  EXPECT_NE(reason("OO.......").find("impossible"), std::string::npos);
  EXPECT_NE(reason("XXXOO....").find("game is over"), std::string::npos);
  EXPECT_NE(reason("OOOXX.XX.").find("O already has three"), std::string::npos);
  EXPECT_NE(reason("XOXXOOOXX").find("board is full"), std::string::npos);
  EXPECT_NE(reason("XXXOOOX..").find("both players"), std::string::npos);
  auto none = choose_robot_move(*Board::parse("X........"), std::vector<std::string>{}, 1);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("no stone"), std::string::npos);
}

}  // namespace
}  // namespace mpseq::tasks::tictactoe
