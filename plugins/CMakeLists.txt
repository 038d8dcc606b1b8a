# plugins: finger generators and optimizers
