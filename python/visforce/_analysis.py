"""placeholder"""
def certify(*a, **k): raise NotImplementedError
def margins(*a, **k): raise NotImplementedError
def tune(*a, **k): raise NotImplementedError
