"""`mjxwalk figure gsn-map | cycle-map | profile DIR`: a folder's figure redrawn from its JSON by
its own command's redraw (what that command's --figure-only did)."""

import os
import sys

REDRAWN = ("gsn-map", "cycle-map", "profile")  # the figures their commands' --figure-only drew


def redraw(a) -> int:
  """figure gsn-map / cycle-map / profile DIR: the command's own redraw from DIR's JSON (what its
  --figure-only did; that flag stays, for the command lines recorded with it)."""
  import argparse
  import json

  import mjxwalk.cli.cycle_map as cycle_map
  import mjxwalk.cli.gsn_map as gsn_map
  import mjxwalk.cli.profile as profile

  ns = argparse.Namespace(**{**vars(a), "out": a.dir, "figure_only": True})
  if a.kind == "gsn-map":
    return gsn_map.cmd_gsn_map(ns)
  if a.kind == "cycle-map":
    return cycle_map.cmd_cycle_map(ns)
  try:
    with open(os.path.join(a.dir, "profile.json"), encoding="utf-8") as f:
      ns.config = json.load(f)["config"]  # the config the profile ran, which its figure reads
  except (OSError, ValueError, KeyError) as e:
    print(f"mjxwalk figure: error: {a.dir}/profile.json: {e}", file=sys.stderr)
    return 2
  return profile.cmd_profile(ns)
