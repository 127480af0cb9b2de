"""A robot and its gait: the DMPs learned from a demonstration, the gait's parameters, grounds, model
variants, robot cards, walks and the gait finder.
"""
