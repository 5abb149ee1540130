# The real-time control loop's sim-free parts (vtla/serve/control_loop.hpp): the tick-indexed chunk
# queue, temporal ensembling, the statistics, and the loop itself against a fake robot and fake
# (slowed) predictors: stale steps dropped, held commands, async vs sync late chunks, history.
vtla_add_test(test_control_loop SOURCES test_control_loop.cpp LINK vtla::vtla)
