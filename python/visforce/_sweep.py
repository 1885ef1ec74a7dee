"""placeholder"""
def sweep(*a, **k): raise NotImplementedError
