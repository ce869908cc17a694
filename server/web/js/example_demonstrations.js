// The tic-tac-toe demonstrations (a copy of examples/tictactoe/moves.sequences: the server serves only
// server/web/), the "Learn a grammar" page's starting text.
export const TICTACTOE_DEMONSTRATIONS = `# Demonstrated tic-tac-toe moves (one per line): the robot picks a stone near or far, places it on
# the left or right half of the board and returns home. 'mpseq induce' learns the paper's grammar (4)
# from them (docs/induction.md). The @terminal lines give the keywords the targets bind to.
@terminal pick_near keywords=stone
@terminal pick_far keywords=stone
@terminal place_left keywords=field
@terminal place_right keywords=field
pick_near close place_right open home
pick_near close place_right open home
pick_far close place_left open home
pick_near close place_left open home
pick_far close place_left open home
pick_far close place_right open home
pick_far close place_left open home
pick_far close place_left open home
pick_far close place_right open home
pick_far close place_left open home
pick_near close place_left open home
pick_far close place_left open home
pick_near close place_right open home
pick_near close place_right open home
pick_far close place_left open home
pick_far close place_right open home
pick_far close place_right open home
pick_far close place_left open home
pick_far close place_left open home
pick_near close place_right open home
pick_near close place_right open home
pick_far close place_left open home
pick_far close place_right open home
pick_far close place_left open home
`;
