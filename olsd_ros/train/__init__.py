"""Training: one trainer for every stage (VAE, structure diffusion, latent diffusion)."""
