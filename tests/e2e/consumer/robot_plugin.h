#pragma once
// The consumer's own interface: nothing of uvd shows here.

/// Records a short demo as task `task` through uvdd at LCM URL `url`, follows it with live
/// frames and prints what came back; returns 0 when subgoals and every goal arrived.
int record_and_follow(const char* url, const char* task);
