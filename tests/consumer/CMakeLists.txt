# Consumer test: added with the install step.
