"""A fuzz case: what it runs and what it expects."""




class Case:
    def __init__(self, category, name, run, expect="either", tokens=(), errors=(ValueError, TypeError),
                 warn=()):
        self.category = category
        self.name = name
        self.run = run              # run(core) -> None, a render result dict, or a list of them
        self.expect = expect        # "reject" | "accept" | "either"
        self.tokens = tuple(tokens)  # a rejection's message must contain one of these
        self.errors = tuple(errors)  # exception types a rejection may raise
        self.warn = tuple(warn)     # an accepted render's warnings must contain each of these


